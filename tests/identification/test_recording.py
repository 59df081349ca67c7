"""Recordings (weld_robot.identification.recording): the synthetic tap test, the shapes checked,
the CSV written and read back, and the refusal of bad CSV files in one line."""
import numpy as np
import pytest

from weld_robot.identification.recording import Recording, read_recording, synthetic_recording, write_recording

# (frequency Hz, damping ratio, amplitude m/s^2, direction): two of test_modes.py's cases
ONE_MODE = [(5.7, 0.02, 1.0, (1.0, 0.3, 0.2))]
TWO_MODES = [(5.7, 0.03, 1.0, (1.0, 0.3, 0.2)),
             (15.6, 0.01, 0.3, (0.1, 1.0, -0.4))]


def test_synthetic_recording_is_the_damped_sinusoid():
    f, zeta, amplitude, direction = 5.7, 0.02, 2.0, (0.0, 3.0, 4.0)
    rec = synthetic_recording([(f, zeta, amplitude, direction)], 2.0, 500.0, 0.0, 1, tap_time=0.3)
    assert rec.t.shape == (1000,) and rec.acceleration.shape == (1000, 3)
    assert np.all(rec.acceleration[rec.t < 0.3] == 0.0)
    tau = rec.t[rec.t >= 0.3] - 0.3
    wn = 2 * np.pi * f
    expected = amplitude * np.exp(-zeta * wn * tau) * np.sin(wn * np.sqrt(1 - zeta ** 2) * tau)
    np.testing.assert_allclose(rec.acceleration[rec.t >= 0.3], np.outer(expected, [0.0, 0.6, 0.8]),
                               atol=1e-12)
    noisy = synthetic_recording([], 20.0, 500.0, 0.1, 5)
    assert noisy.acceleration.std(axis=0) == pytest.approx([0.1] * 3, rel=0.03)


def test_recording_checks_its_shapes():
    with pytest.raises(ValueError, match=r"here: t has shape \(5,\) and acceleration \(5, 2\); \(m,\) and \(m, 3\)"):
        Recording(np.arange(5.0), np.zeros((5, 2)), "here")
    rec = Recording([0.0, 1.0], [[0, 0, 0], [1, 2, 3]], "here")
    assert rec.t.dtype == float and not rec.acceleration.flags.writeable


@pytest.mark.parametrize("mode, match", [
    ((300.0, 0.02, 1.0, (1, 0, 0)), r"0 < frequency < 250 Hz \(Nyquist\)"),
    ((5.0, 1.2, 1.0, (1, 0, 0)), "0 <= damping < 1"),
    ((5.0, 0.02, 1.0, (0, 0, 0)), "non-zero direction"),
])
def test_synthetic_recording_refuses_bad_modes(mode, match):
    with pytest.raises(ValueError, match=match):
        synthetic_recording([mode], 2.0, 500.0, 0.0, 1)


# ------------------------------------------------------------------------------------------ CSV

def test_round_trip(tmp_path):
    rec = synthetic_recording(TWO_MODES, 1.0, 800.0, 0.03, 11)
    path = write_recording(rec, tmp_path / "sub" / "rec.csv")
    back = read_recording(path)
    np.testing.assert_array_equal(back.t, rec.t)
    np.testing.assert_array_equal(back.acceleration, rec.acceleration)
    assert back.source == str(path)
    assert path.read_text().splitlines()[0] == "t,ax,ay,az"
    assert not [p for p in path.parent.iterdir() if p.name != "rec.csv"]      # no temporary left


def test_columns_in_any_order(tmp_path):
    rec = synthetic_recording(ONE_MODE, 0.5, 500.0, 0.03, 12, tap_time=0.1)
    rows = ["az, t ,ax,ay"] + [f"{a[2]!r},{t!r},{a[0]!r},{a[1]!r}"
                               for t, a in zip(rec.t.tolist(), rec.acceleration.tolist())]
    (tmp_path / "rec.csv").write_text("\n".join(rows) + "\n\n")
    back = read_recording(tmp_path / "rec.csv")
    np.testing.assert_array_equal(back.t, rec.t)
    np.testing.assert_array_equal(back.acceleration, rec.acceleration)


def good_rows(n: int = 100) -> list[list[str]]:
    """Rows of a valid recording at 500 Hz (row k of the file is rows[k - 2])."""
    return [[repr(i / 500), "0.1", "-0.2", "9.81"] for i in range(n)]


def edited(row: int, column: int, value: str) -> list[list[str]]:
    """good_rows() with file row ``row``, column ``column`` (0 = t) set to ``value``."""
    rows = good_rows()
    rows[row - 2][column] = value
    return rows


def nonuniform() -> list[list[str]]:
    """good_rows() with a 5 % longer step into file row 42."""
    rows = good_rows()
    for k in range(40, 100):
        rows[k][0] = repr((k + 0.05) / 500)
    return rows


def csv_file(tmp_path, rows, header="t,ax,ay,az"):
    path = tmp_path / "rec.csv"
    path.write_text("\n".join([header] + [",".join(r) for r in rows]) + "\n")
    return path


def raw_file(tmp_path, data: bytes):
    path = tmp_path / "rec.csv"
    path.write_bytes(data)
    return path


BAD_CSV = {   # what is wrong: (the file, made in tmp_path; what the one-line refusal says)
    "missing": (lambda p: p / "missing.csv", "missing.csv: no such file; a CSV with the header t,ax,ay,az"),
    "a folder": (lambda p: p, "is not a file"),
    "binary": (lambda p: raw_file(p, b"\x89PNG\r\n\x1a\n\x00\x00"), "rec.csv: binary content at byte 8; a text CSV"),
    "not UTF-8": (lambda p: raw_file(p, b"t,ax,ay,az\n\xff\xfe\n"), "rec.csv: binary content at byte 11"),
    "empty": (lambda p: raw_file(p, b""), "rec.csv: empty"),
    "column missing": (lambda p: csv_file(p, good_rows(), "t,ax,ay"),
                       "rec.csv: header 't,ax,ay'; the columns t,ax,ay,az"),
    "column misnamed": (lambda p: csv_file(p, good_rows(), "time,ax,ay,az"), "header 'time,ax,ay,az'"),
    "column twice": (lambda p: csv_file(p, good_rows(), "t,ax,ay,ay"), "header 't,ax,ay,ay'"),
    "extra column": (lambda p: csv_file(p, [r + ["1"] for r in good_rows()], "t,ax,ay,az,temp"),
                     "header 't,ax,ay,az,temp'"),
    "text cell": (lambda p: csv_file(p, edited(17, 2, "abc")), "rec.csv: row 17, column ay: 'abc' is not a number"),
    "empty cell": (lambda p: csv_file(p, edited(30, 0, "")), "row 30, column t: '' is not a number"),
    "nan": (lambda p: csv_file(p, edited(5, 3, "nan")), "row 5, column az: 'nan' is not finite"),
    "inf": (lambda p: csv_file(p, edited(9, 1, "-inf")), "row 9, column ax: '-inf' is not finite"),
    "short row": (lambda p: csv_file(p, good_rows()[:10] + [["0.1", "1"]] + good_rows()[11:]),
                  "row 12: 2 cells '0.1,1'; 4 expected"),
    "too few samples": (lambda p: csv_file(p, good_rows(40)), "rec.csv: 40 samples; at least 64 expected"),
    "time going back": (lambda p: csv_file(p, edited(20, 0, repr(16 / 500))),
                        "row 20, column t: 0.032 s is not after the previous time 0.034 s; strictly increasing"),
    "non-uniform": (lambda p: csv_file(p, nonuniform()),
                    "row 42, column t: step 0.0021 s differs from the median step 0.002 s by 5 %; "
                    "uniform sampling within 1 % expected"),
}


@pytest.mark.parametrize("what", list(BAD_CSV))
def test_bad_csv_is_refused_in_one_line(tmp_path, what):
    make, message = BAD_CSV[what]
    with pytest.raises(ValueError) as err:
        read_recording(make(tmp_path))
    assert message in str(err.value)
    assert "\n" not in str(err.value)
