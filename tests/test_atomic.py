"""Files are written with the mode an ordinary open gives them under the process's umask, not the
temporary file's 0600."""
import os
import stat

import pytest

from weld_robot.atomic import write_atomic


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o027, 0o640), (0o077, 0o600)])
def test_the_umask_decides_the_mode(tmp_path, umask, mode):
    old = os.umask(umask)
    try:
        path = write_atomic(tmp_path / "a" / "x.csv", "t\n0\n")
        write_atomic(path, b"t\n1\n")                       # over an existing file too
    finally:
        os.umask(old)
    assert stat.S_IMODE(path.stat().st_mode) == mode and path.read_text() == "t\n1\n"
    assert os.listdir(path.parent) == ["x.csv"]                  # no temporary file left


def test_csv_text_writes_numbers_as_a_reader_expects():
    """Integers stay integers, a negative zero is 0.0, NaN is nan."""
    import numpy as np
    from weld_robot.reports.files import csv_text
    text = csv_text(["a", "b", "c"], [[1, -0.0, np.float64(-0.0)], [np.int64(2), 0.5, float("nan")]])
    assert text == "a,b,c\n1,0.0,0.0\n2,0.5,nan\n"
