"""Running `weld-robot` as a user would: a subprocess in a temporary folder."""
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SIX_R = ROOT / "tests" / "data" / "six_r_seam.yaml"


def weld_robot(*args: str, cwd: Path, timeout: float = 600) -> subprocess.CompletedProcess:
    """`weld-robot ARGS` in ``cwd`` (the venv's console script, else the module)."""
    exe = shutil.which("weld-robot", path=str(Path(sys.executable).parent))
    cmd = [exe] if exe else [sys.executable, "-m", "weld_robot.cli.main"]
    return subprocess.run([*cmd, *args], cwd=cwd, capture_output=True, text=True, timeout=timeout)


def one_line_error(r: subprocess.CompletedProcess, *words: str) -> str:
    """Assert exit status 2 and one stderr line holding every word (case-insensitive); the line."""
    assert r.returncode == 2, (r.returncode, r.stderr[-2000:])
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    for w in words:
        assert w.lower() in lines[0].lower(), (w, lines[0])
    return lines[0]
