"""experiments/identify_modes.py: a synthetic tap test with known modes and noise, through the
script a user runs; and a file that is not a recording, refused in one line."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from weld_robot.identification.recording import synthetic_recording, write_recording

ROOT = Path(__file__).resolve().parents[2]
MODES = [(6.2, 0.02, 1.0, np.array([1.0, 0.2, 0.1])), (17.5, 0.03, 0.4, np.array([0.1, 1.0, 0.3]))]


def run(*args: str, cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(ROOT / "experiments" / "identify_modes.py"), *args],
                          cwd=cwd, capture_output=True, text=True, timeout=300)


def test_identify_modes_finds_the_recordings_modes(tmp_path):
    write_recording(synthetic_recording(MODES, duration=8.0, rate_hz=500.0, noise=0.01, seed=3), tmp_path / "tap.csv")
    r = run("tap.csv", "--out", "m", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    modes = json.loads((tmp_path / "m" / "modes.json").read_text())
    assert [set(m) >= {"frequency_hz", "damping_ratio", "amplitude"} for m in modes] == [True] * len(modes)
    assert modes[0]["frequency_hz"] == pytest.approx(6.2, rel=5e-3)       # strongest first
    assert modes[1]["frequency_hz"] == pytest.approx(17.5, rel=5e-3)
    assert modes[0]["damping_ratio"] == pytest.approx(0.02, rel=0.2)
    assert (tmp_path / "m" / "psd.png").stat().st_size > 10_000


def test_a_binary_file_is_refused_in_one_line(tmp_path):
    (tmp_path / "tap.csv").write_bytes(b"\x89PNG\r\n\x1a\n\x00\x00")
    r = run("tap.csv", "--out", "m", cwd=tmp_path)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1 and "tap.csv" in r.stderr
    assert not (tmp_path / "m").exists()


def test_a_tap_lost_in_the_noise_needs_its_start(tmp_path):
    """A recording whose tap does not stand out of its noise: exit 2, one line, nothing written;
    with --start the modes are read and printed with their standard errors."""
    write_recording(synthetic_recording(MODES, duration=6.0, rate_hz=500.0, noise=0.6, seed=4, tap_time=0.5),
                    tmp_path / "tap.csv")
    r = run("tap.csv", "--out", "m", cwd=tmp_path)
    assert r.returncode == 2 and len(r.stderr.strip().splitlines()) == 1, r.stderr
    assert "no tap stands out of the recording's noise" in r.stderr and not (tmp_path / "m").exists()
    r = run("tap.csv", "--out", "m", "--start", "0.505", cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    modes = json.loads((tmp_path / "m" / "modes.json").read_text())
    assert modes[0]["frequency_hz"] == pytest.approx(6.2, rel=5e-3)
    assert "+-" in r.stdout and modes[0]["frequency_se_hz"] > 0
