"""Ctrl-C: a command ends within a few seconds with one line and exit status 130, its workers
with it, and an interrupted optimisation resumes to the front of the uninterrupted run."""
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from cli_helpers import weld_robot

RUN = ("--pop", "8", "--gen", "4", "--seed", "3", "--workers", "2")


def interrupted_run(out: Path, cwd: Path) -> tuple[subprocess.CompletedProcess, float]:
    """optimize started in its own process group, sent SIGINT (as a terminal's Ctrl-C reaches the
    whole group) once its first generation's checkpoint is written: the result and the seconds
    from the signal to the exit."""
    exe = shutil.which("weld-robot", path=str(Path(sys.executable).parent))
    proc = subprocess.Popen([exe, "optimize", *RUN, "--out", str(out)], cwd=cwd, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    deadline = time.monotonic() + 600
    while not (out / "checkpoint.pkl").exists() and time.monotonic() < deadline and proc.poll() is None:
        time.sleep(0.2)
    time.sleep(1.0)                                     # into the next generation's evaluations
    os.killpg(proc.pid, signal.SIGINT)
    sent = time.monotonic()
    stdout, stderr = proc.communicate(timeout=60)
    elapsed = time.monotonic() - sent
    return subprocess.CompletedProcess(proc.args, proc.returncode, stdout, stderr), elapsed


def own_lines(stderr: str) -> list[str]:
    """stderr without Drake's INFO lines."""
    return [line for line in stderr.strip().splitlines() if not line.startswith("INFO:")]


@pytest.mark.slow
def test_ctrl_c_ends_optimize_and_the_resume_gives_the_same_front(tmp_path):
    r, elapsed = interrupted_run(tmp_path / "run", tmp_path)
    assert r.returncode == 130, r.stderr[-3000:]
    assert elapsed < 5.0
    lines = own_lines(r.stderr)
    assert len(lines) == 1 and "interrupted" in lines[0] and "Traceback" not in r.stderr
    resumed = weld_robot("optimize", *RUN, "--out", str(tmp_path / "run"), cwd=tmp_path)
    assert resumed.returncode == 0, resumed.stderr[-2000:]
    whole = weld_robot("optimize", *RUN, "--out", str(tmp_path / "whole"), cwd=tmp_path)
    assert whole.returncode == 0, whole.stderr[-2000:]
    assert (tmp_path / "run" / "pareto.csv").read_text() == (tmp_path / "whole" / "pareto.csv").read_text()
