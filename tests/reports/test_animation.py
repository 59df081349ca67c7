"""The Meshcat replay opens offline in headless Chromium and draws the arm."""
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from matplotlib.image import imread

ROOT = Path(__file__).resolve().parents[2]
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


def screenshot(html: Path, png: Path, profile: Path) -> np.ndarray:
    subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
                    "--disable-quic", "--no-first-run", "--disable-component-update", "--disable-sync",
                    f"--user-data-dir={profile}", "--window-size=1000,700", "--virtual-time-budget=8000",
                    f"--screenshot={png}", html.as_uri()], check=True, capture_output=True, timeout=120)
    return imread(png)[..., :3]


@pytest.mark.skipif(CHROMIUM is None, reason="chromium is not installed (.ci/run installs it)")
def test_weld_html_draws_the_arm_offline(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "experiments" / "animate.py"), "--magnify", "1000",
                        "--out", "a"], cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr
    html = tmp_path / "a" / "weld.html"
    text = html.read_text()
    assert "magnified 1000x" in text.split("</title>")[0]
    assert (tmp_path / "a" / "scheme_vs_quintic.png").stat().st_size > 10_000
    # an empty scene, rendered the same way, for comparison
    from pydrake.geometry import Meshcat
    empty = tmp_path / "empty.html"
    empty.write_text(Meshcat().StaticHtml())
    shot = screenshot(html, tmp_path / "weld.png", tmp_path / "profile1")
    blank = screenshot(empty, tmp_path / "empty.png", tmp_path / "profile2")
    assert shot.std() > 0.02                                  # not a blank page
    diff = np.abs(shot - blank).max(axis=2)
    assert (diff > 0.2).mean() > 0.002                        # the arm's pixels differ from the empty scene
    # the arm's orange beams are there
    orange = (shot[..., 0] > 0.8) & (shot[..., 1] > 0.35) & (shot[..., 1] < 0.7) & (shot[..., 2] < 0.3)
    assert orange.sum() > 300
