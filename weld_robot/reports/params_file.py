"""Write fitted values back into a parameters file through a YAML library (comments kept)."""
from __future__ import annotations

import io
from pathlib import Path

import numpy as np
from ruamel.yaml import YAML

from weld_robot.atomic import write_atomic
from weld_robot.flex.calibration import get_value
from weld_robot.robot.params import load_params


def write_values(path: str | Path, values: dict[str, float]) -> Path:
    """Set the dotted-path ``values`` in the YAML file ``path`` (round trip: comments and layout
    kept), check that the result loads and holds them, and replace the file atomically.

    Raises:
        ValueError: a key that is not in the file, or a result that does not validate.
    """
    path = Path(path)
    yaml = YAML()
    yaml.preserve_quotes = True
    yaml.width = 4096                               # never re-wrap a line
    yaml.indent(mapping=2, sequence=4, offset=2)    # models/params.yaml's own layout
    data = yaml.load(path.read_text())
    for key, value in values.items():
        node = data
        *head, last = key.split(".")
        for part in head:
            if part not in node:
                raise ValueError(f"{path}: key {key} not found")
            node = node[part]
        if last not in node:
            raise ValueError(f"{path}: key {key} not found")
        node[last] = float(f"{value:.6g}")
    buf = io.StringIO()
    yaml.dump(data, buf)
    tmp = path.with_name(f".{path.name}.check.yaml")
    try:
        tmp.write_text(buf.getvalue())
        check = load_params(tmp)
        for key, value in values.items():
            if not np.isclose(get_value(check, key), value, rtol=1e-5):
                raise ValueError(f"{path}: writing {key} = {value} failed")
    finally:
        tmp.unlink(missing_ok=True)
    return write_atomic(path, buf.getvalue())
