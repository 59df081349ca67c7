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
