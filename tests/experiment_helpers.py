"""Running an experiment script as a user does: a subprocess in a folder of its own."""
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run(script: str, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    """The experiment script ``script`` (a file of experiments/) with ``args``, run in ``cwd``
    (its output captured as text)."""
    return subprocess.run([sys.executable, str(ROOT / "experiments" / script), *args],
                          cwd=cwd, capture_output=True, text=True, timeout=600)
