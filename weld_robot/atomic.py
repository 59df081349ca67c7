"""The one atomic file writer: every file the package writes goes through :func:`write_atomic`.

A reader never sees a half-written file: the data go to a temporary file in the same folder,
are flushed to disk, and the temporary file is renamed over the target (atomic on POSIX).  The
file gets the mode an ordinary ``open`` would give it (0666 less the process's umask: 0644 under
the usual 022), not the 0600 of the temporary file, so another account can read what is written.
"""
from __future__ import annotations

import os
import tempfile
from pathlib import Path


def _umask() -> int:
    mask = os.umask(0o022)              # reading the umask means setting it: put it straight back
    os.umask(mask)
    return mask


def file_mode() -> int:
    """The permission bits a new file gets under the process's umask (0o666 & ~umask)."""
    return 0o666 & ~_umask()


def folder_mode() -> int:
    """The permission bits a new folder gets under the process's umask (0o777 & ~umask)."""
    return 0o777 & ~_umask()


def write_atomic(path: str | Path, data: str | bytes) -> Path:
    """Write ``data`` (text, UTF-8, or bytes) to ``path`` atomically; parents are created.

    Returns the path written.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    raw = data.encode() if isinstance(data, str) else data
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as f:
            f.write(raw)
            f.flush()
            os.fchmod(f.fileno(), file_mode())
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return path
