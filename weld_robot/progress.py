"""Progress bars for long runs: tqdm on stderr, shown only when stderr is a terminal (the printed
log lines stay the record, and tests' output is untouched)."""
from __future__ import annotations

import sys

from tqdm import tqdm


def progress_bar(total: float, desc: str, unit: str, done: float = 0) -> tqdm:
    """A bar of ``total`` ``unit`` (``done`` already), labelled ``desc``."""
    return tqdm(total=total, initial=done, unit=unit, desc=desc, file=sys.stderr,
                disable=not sys.stderr.isatty(), leave=False, dynamic_ncols=True)
