"""Smoke tests: every experiment script runs in a temporary folder with shrunken settings."""
import json
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def run(script: str, *args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(ROOT / "experiments" / script), *args],
                          cwd=cwd, capture_output=True, text=True, timeout=600)


def test_reproduce_paper_writes_model_summary(tmp_path):
    r = run("reproduce_paper.py", "--out", str(tmp_path / "paper"), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    summary = json.loads((tmp_path / "paper" / "model.json").read_text())
    assert summary["arc_length_m"] == pytest.approx(0.2076, abs=1e-4)
    assert (tmp_path / "paper" / "arm_poses.png").stat().st_size > 10_000
