"""A measured torch path against the seam: a synthetic measurement of a known path (the seam plus
a cross-track error of known shape, lagging the plan by a known distance), on a clock 50 ms off,
with 20 um of noise on every coordinate, at 2 kHz (the reference diagram's log rate): the cross-track maximum within 5 um of the truth, the
clock offset within 2 ms, the lag recovered; bad files refused in one line."""
import numpy as np
import pytest

from weld_robot.studies.measured import MeasuredPath, compare_measured, read_measured
from weld_robot.trajectory.double_s import DoubleS


class Seam:
    """A straight seam along x (m), the torch pointing down."""
    length = 0.2

    def position(self, s):
        s = np.asarray(s, float)
        return np.stack([0.5 + s, 0.1 + 0 * s, 0.3 + 0 * s], axis=-1)

    def rotation(self, s):
        return np.diag([1.0, -1.0, -1.0])


def synthetic(offset=0.05, noise=20e-6, lag=30e-6, rate=2000.0, seed=4):
    """The plan's law, its samples' (t, s), the measurement, the true cross-track maximum over the
    weld and the true largest lag (behind by ``lag`` m at the law's peak acceleration, ahead at its
    peak deceleration)."""
    law = DoubleS(0.0, 0.2, 0.05, 0.2, 1.0)
    t_plan = np.arange(0.0, law.duration + 1e-9, 0.004)
    s_plan = law.evaluate(t_plan)[0]
    t = np.arange(-0.3, law.duration + 0.3, 1 / rate)                   # the plan's clock
    _, _, acc, _ = law.evaluate(t)
    s_true = np.clip(law.evaluate(t)[0] - lag * acc / 0.2, 0, 0.2)
    cross = np.column_stack([0 * t, 0.2e-3 * np.sin(2 * np.pi * 3 * t) + 0.1e-3, -0.15e-3 * np.cos(2 * np.pi * 2 * t)])
    p = Seam().position(s_true) + cross
    rng = np.random.default_rng(seed)
    measured = MeasuredPath(t + offset, p + noise * rng.normal(size=p.shape), None, "synthetic")
    w = law.cruise()
    inside = (t >= w[0]) & (t <= w[1])
    return law, t_plan, s_plan, measured, float(np.linalg.norm(cross[inside], axis=1).max())


def test_the_lag_beyond_a_delay():
    """With the weld window the whole motion: the largest lag (30 um at the peak acceleration and
    deceleration) within 15 um (the budget: the smoothed noise, a few um, and the offset's own error
    of about 0.1 ms times the 50 mm/s cruise, 5 um, both of either sign), the offset within 2 ms."""
    law, t_plan, s_plan, measured, _ = synthetic()
    r = compare_measured(Seam(), measured, t_plan, s_plan, (0.0, law.duration))
    assert abs(r["clock_offset_s"] - 0.05) < 2e-3
    assert r["along_track"]["lag_max_mm"] == pytest.approx(0.03, abs=0.015)


def test_the_cross_track_maximum_and_the_clock_offset():
    law, t_plan, s_plan, measured, truth = synthetic()
    r = compare_measured(Seam(), measured, t_plan, s_plan, law.cruise())
    assert abs(r["cross_track"]["max_mm"] - truth * 1e3) < 5e-3
    assert abs(r["clock_offset_s"] - 0.05) < 2e-3
    assert r["cross_track"]["raw_max_mm"] > truth * 1e3 + 0.02                 # the noise the smoothing removes
    assert r["cross_track"]["noise_rms_mm"] == pytest.approx(20e-3 * np.sqrt(2), rel=0.15)   # two cross components


def write(tmp_path, text):
    p = tmp_path / "torch.csv"
    p.write_text(text)
    return p


@pytest.mark.parametrize("text, words", [
    ("", "empty"),
    ("t,x,y\n" + "0,1,2\n" * 20, "no column 'z'"),
    ("t,x,y,z\n0,1,2,3\n0.1,1,2,oops\n", "row 3, column z: 'oops' is not a number"),
    ("t,x,y,z\n0,1,2,3\n0.1,1,2\n", "row 3, column z: missing is not a number"),
    ("t,x,y,z\n" + "".join(f"{k * 0.01},1,2,3\n" for k in range(5)), "at least 10"),
    ("t,x,y,z\n" + "".join(f"{k * 0.01 if k != 4 else 0.0},1,2,3\n" for k in range(12)), "times must increase"),
    ("t,x,y,z,qw,qx\n" + "0,1,2,3,1,0\n" * 12, "all of qw, qx, qy, qz"),
    ("t,x,y,z,qw,qx,qy,qz\n" + "".join(f"{k * 0.01},1,2,3,2,0,0,0\n" for k in range(12)), "norm"),
])
def test_bad_files_are_refused_in_one_line(tmp_path, text, words):
    with pytest.raises(ValueError) as err:
        read_measured(write(tmp_path, text))
    assert words in str(err.value) and "\n" not in str(err.value)


def test_a_good_file_reads(tmp_path):
    rows = "".join(f"{k * 0.01},{0.5 + k * 1e-3},0.1,0.3,1,0,0,0\n" for k in range(12))
    m = read_measured(write(tmp_path, "t,x,y,z,qw,qx,qy,qz,extra\n".replace(",extra", "") + rows))
    assert m.p.shape == (12, 3) and m.quat.shape == (12, 4)


def test_a_measurement_in_mm_or_off_the_seam_is_refused():
    """Coordinates in mm (1000 x) or a path 0.3 m away are not this plan's torch: one line."""
    law, t_plan, s_plan, measured, _ = synthetic()
    for p, words in ((measured.p * 1e3, "not in m"), (measured.p + [0.0, 0.3, 0.0], "mm from the seam")):
        with pytest.raises(ValueError, match=words) as err:
            compare_measured(Seam(), MeasuredPath(measured.t, p, None, "m.csv"), t_plan, s_plan, law.cruise())
        assert "\n" not in str(err.value)


def test_a_measurement_that_covers_part_of_the_weld_says_so():
    law, t_plan, s_plan, measured, _ = synthetic()
    whole = compare_measured(Seam(), measured, t_plan, s_plan, law.cruise())
    assert whole["weld_window_covered"] == pytest.approx(1.0) and "warnings" not in whole
    w0, w1 = law.cruise()
    keep = measured.t <= 0.05 + w0 + 0.3 * (w1 - w0)          # the device's clock runs 50 ms ahead
    part = compare_measured(Seam(), MeasuredPath(measured.t[keep], measured.p[keep], None, "m.csv"), t_plan, s_plan,
                            law.cruise())
    assert part["weld_window_covered"] == pytest.approx(0.3, abs=0.02)
    assert "covers 30% of the weld window" in part["warnings"][0]
