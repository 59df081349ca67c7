"""Typed YAML files: Drake's ``yaml_load_typed`` behind a walk that names the bad field.

``yaml_load_typed`` refuses unknown keys and ill-typed values, but its messages do not say where
(``could not convert string to float: 'x'``).  :func:`load_typed` first walks the raw YAML against
the dataclass schema and raises ``ValueError`` naming the dotted field, the value and the reason,
then lets Drake build the dataclasses.

Which fields must be present: a field whose type is ``Optional[...]`` may be absent (None), and so
may a field with a real default; a field whose default is NaN, "" or an empty list must be given,
and so must a nested dataclass with such a field.
"""
from __future__ import annotations

import dataclasses as dc
import math
import types
import typing
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_load_typed

# libyaml's safe loader where PyYAML was built with it (ten times faster), else PyYAML's own
_SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def _optional_inner(hint):
    """X for Optional[X] (or X | None), else None."""
    if typing.get_origin(hint) in (typing.Union, types.UnionType):
        args = [a for a in typing.get_args(hint) if a is not type(None)]
        if len(args) == 1 and len(typing.get_args(hint)) == 2:
            return args[0]
    return None


def _required(f: dc.Field, hint) -> bool:
    if _optional_inner(hint) is not None:
        return False
    if dc.is_dataclass(hint):         # needed when any of its own fields is
        inner = typing.get_type_hints(hint)
        return any(_required(g, inner[g.name]) for g in dc.fields(hint))
    if f.default is not dc.MISSING:
        d = f.default
        return (isinstance(d, float) and math.isnan(d)) or d == ""
    if f.default_factory is not dc.MISSING:
        d = f.default_factory()
        return isinstance(d, (list, dict)) and len(d) == 0
    return True


def number(name: str, value: object) -> float:
    """``value`` as a finite float; ValueError naming ``name`` otherwise.  PyYAML reads ``1e5``
    (no dot) as a string, Drake's loader as a number: both are accepted."""
    if isinstance(value, str):
        try:
            value = float(value)
        except ValueError:
            raise ValueError(f"{name} = {value!r} is not a number") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ValueError(f"{name} = {value!r} is not a number")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name} = {v} is missing or not finite")
    return v


def _check(hint, value, name: str) -> None:
    inner = _optional_inner(hint)
    if inner is not None:
        if value is not None:
            _check(inner, value, name)
        return
    if dc.is_dataclass(hint):
        check_mapping(hint, value, name)
    elif typing.get_origin(hint) is list:
        if not isinstance(value, list):
            raise ValueError(f"{name} = {value!r} must be a list")
        (item,) = typing.get_args(hint)
        for i, v in enumerate(value):
            _check(item, v, f"{name}[{i}]")
    elif typing.get_origin(hint) is dict:
        if not isinstance(value, dict):
            raise ValueError(f"{name} = {value!r} must be a mapping")
        _, item = typing.get_args(hint)
        for k, v in value.items():
            _check(item, v, f"{name}.{k}")
    elif hint is float:
        number(name, value)
    elif hint is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise ValueError(f"{name} = {value!r} is not a whole number")
    elif hint is bool:
        if not isinstance(value, bool):
            raise ValueError(f"{name} = {value!r} must be true or false")
    elif hint is str:
        if not isinstance(value, str):
            raise ValueError(f"{name} = {value!r} must be a string")


def check_mapping(schema: type, raw: object, prefix: str = "") -> None:
    """Walk raw YAML (a mapping) against a dataclass schema; ValueError names the first missing,
    unknown or ill-typed field (dotted, with list indices)."""
    where = prefix or "the file"
    if not isinstance(raw, dict):
        raise ValueError(f"{where} must be a mapping of fields, got {raw!r}")
    hints = typing.get_type_hints(schema)
    known = [f.name for f in dc.fields(schema)]
    extra = sorted(set(raw) - set(known), key=str)
    if extra:
        name = f"{prefix}.{extra[0]}" if prefix else str(extra[0])
        raise ValueError(f"{name} is not a known field (known: {', '.join(known)})")
    for f in dc.fields(schema):
        name = f"{prefix}.{f.name}" if prefix else f.name
        if f.name not in raw:
            if _required(f, hints[f.name]):
                raise ValueError(f"{name} is missing")
            continue
        _check(hints[f.name], raw[f.name], name)


def load_typed(schema: type, path: str | Path, what: str = "file"):
    """Load the YAML file ``path`` into the dataclass ``schema``.

    Raises:
        ValueError: ``"<path>: <field> ..."`` for a missing file, bad YAML, or a missing,
            unknown or ill-typed field.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{what} {path} does not exist")
    try:
        raw = yaml.load(path.read_text(), Loader=_SAFE_LOADER)
    except yaml.YAMLError as err:
        raise ValueError(f"{path}: not valid YAML ({str(err).splitlines()[0]})") from None
    try:
        check_mapping(schema, raw)
    except ValueError as err:
        raise ValueError(f"{path}: {err}") from None
    return yaml_load_typed(schema=schema, filename=str(path), allow_schema_with_no_yaml=True)
