"""The experiment scripts are thin wrappers that a process pool can import: run under another
name (as multiprocessing's spawn imports the main module in every worker) they define their
command and do nothing (without the __main__ guard each worker would start the whole job again)."""
import runpy
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCRIPTS = sorted((ROOT / "experiments").glob("*.py"))


@pytest.mark.parametrize("script", SCRIPTS, ids=[s.name for s in SCRIPTS])
def test_importing_a_script_runs_nothing(script):
    namespace = runpy.run_path(str(script), run_name="__mp_main__")
    assert callable(namespace["main"])
