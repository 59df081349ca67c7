"""Result files: JSON and CSV, written through the one atomic writer."""
from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import numpy as np

from weld_robot.atomic import write_atomic


def plain(obj):
    """numpy arrays and scalars (nested in dicts, lists, tuples) as plain Python values."""
    if isinstance(obj, dict):
        return {k: plain(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [plain(v) for v in obj]
    if isinstance(obj, np.ndarray):
        return plain(obj.tolist())
    if isinstance(obj, np.generic):
        return obj.item()
    return obj


def write_json(data: dict, path: str | Path) -> Path:
    """``data`` as indented JSON, atomically."""
    return write_atomic(path, json.dumps(plain(data), indent=2))


def csv_text(header: list[str] | None, rows) -> str:
    """CSV text of ``header`` (None: none) and ``rows`` (iterables of values); a negative zero is
    written as 0.0."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    if header is not None:
        w.writerow(header)
    w.writerows([v + 0.0 if isinstance(v, float) else v for v in plain(list(r))] for r in rows)
    return buf.getvalue()


def write_csv(path: str | Path, header: list[str], rows) -> Path:
    """A CSV file with ``header`` and ``rows`` (iterables of values), atomically."""
    return write_atomic(path, csv_text(header, rows))
