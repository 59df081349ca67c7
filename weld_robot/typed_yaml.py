"""Typed YAML files: Drake's ``yaml_load_typed`` behind a walk that names the bad field.

``yaml_load_typed`` refuses unknown keys and ill-typed values, but its messages do not say where
(``could not convert string to float: 'x'``).  :func:`load_typed` first walks the raw YAML against
the dataclass schema and raises ``ValueError`` naming the dotted field, the value and the reason,
then lets Drake build the dataclasses.

Fields whose metadata says ``{"yaml": False}`` are not read from a file (the file they came
from, say): a file that names one is refused like an unknown field.

:func:`load_typed` also takes overrides, ``{"dotted.key[0]": value}``, applied to the raw YAML
before it is checked, so that an override is held to the same schema as the file.

Which fields must be present: a field whose type is ``Optional[...]`` may be absent (None), and so
may a field with a real default; a field whose default is NaN, "", an empty list or an empty tuple
must be given, and so must a nested dataclass with such a field.

A frozen schema (``@dataclass(frozen=True)``, lists as ``tuple[X, ...]``) is built by this module's
own walk (:func:`build`) instead: Drake's loader sets each field on a default instance, which a
frozen dataclass refuses.  The walk is the one that checked the file, so the two cannot disagree.
"""
from __future__ import annotations

import dataclasses as dc
import json
import math
import types
import typing
from pathlib import Path

import yaml
from pydrake.common.yaml import yaml_load_typed

# libyaml's safe loader where PyYAML was built with it (far faster), else PyYAML's own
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
        return (isinstance(d, float) and math.isnan(d)) or d == "" or d == ()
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
    elif typing.get_origin(hint) in (list, tuple):
        if not isinstance(value, (list, tuple)):
            raise ValueError(f"{name} = {value!r} must be a list")
        item = typing.get_args(hint)[0]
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
    known = [f.name for f in dc.fields(schema) if f.metadata.get("yaml", True)]
    extra = sorted(set(raw) - set(known), key=str)
    if extra:
        name = f"{prefix}.{extra[0]}" if prefix else str(extra[0])
        raise ValueError(f"{name} is not a known field (known: {', '.join(known)})")
    for f in dc.fields(schema):
        if not f.metadata.get("yaml", True):
            continue
        name = f"{prefix}.{f.name}" if prefix else f.name
        if f.name not in raw:
            if _required(f, hints[f.name]):
                raise ValueError(f"{name} is missing")
            continue
        _check(hints[f.name], raw[f.name], name)


def _key_parts(key: str) -> list[str | int]:
    """``"a.b[2].c"`` -> ["a", "b", 2, "c"]."""
    parts: list[str | int] = []
    for piece in key.split("."):
        name, *idx = piece.replace("]", "").split("[")
        if name:
            parts.append(name)
        parts += [int(i) for i in idx]
    return parts


def _dotted(parts: list[str | int]) -> str:
    """["a", "b", 2, "c"] -> ``"a.b[2].c"``."""
    return "".join(f"[{p}]" if isinstance(p, int) else (f".{p}" if i else p) for i, p in enumerate(parts))


def _missing(parts: list[str | int], k: int, node) -> str:
    """Why ``parts[k]`` cannot be looked up in ``node``, and what would be valid."""
    here, part = _dotted(parts[:k]), parts[k]
    if isinstance(node, list):
        if isinstance(part, str) and part.isdigit():
            return f"{here} is a list: index it as {here}[{part}]"
        if isinstance(part, int):
            valid = f"[0] to [{len(node) - 1}]" if node else "none"
            return f"{_dotted(parts[:k + 1])} is not in the file: {here} has {len(node)} entries ({valid})"
        return f"{here} is a list: {part!r} is not an index (write {here}[0].{part})"
    return f"{_dotted(parts[:k + 1])} is not in the file"


def apply_overrides(raw: dict, overrides: dict) -> dict:
    """A copy of the raw mapping with each ``"dotted.key[i]": value`` set (a missing mapping on
    the way is made, so that a section the file leaves at its defaults can be set; a list
    element must exist; the schema's check then refuses a name it does not know).  ValueError
    names a key that cannot be set."""
    import copy
    out = copy.deepcopy(raw)
    for key, value in overrides.items():
        try:
            parts = _key_parts(key)
        except ValueError:
            raise ValueError(f"override {key!r}: not a dotted key (like limits.torque or seam.segments[0].arc.radius)") from None
        node = out
        for k, part in enumerate(parts[:-1]):
            if isinstance(part, str) and isinstance(node, dict) and node.get(part) is None \
                    and isinstance(parts[k + 1], str):
                node[part] = {}
            try:
                node = node[part]
            except (KeyError, IndexError, TypeError):
                raise ValueError(f"override {key!r}: {_missing(parts, k, node)}") from None
        try:
            node[parts[-1]] = copy.deepcopy(value)
        except (IndexError, TypeError):
            why = _missing(parts, len(parts) - 1, node) if isinstance(node, list) else f"{parts[-1]} cannot be set there"
            raise ValueError(f"override {key!r}: {why}") from None
    return out


def read_yaml(path: str | Path, what: str = "file") -> object:
    """The raw YAML of ``path``; ValueError (one line, naming the file) for a missing, unreadable,
    binary or ill-formed file, with the line and column of a syntax error."""
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"{what} {path} does not exist")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise ValueError(f"{path}: not a YAML {what} (it is not UTF-8 text; a binary file?)") from None
    except OSError as err:
        raise ValueError(f"{path}: cannot be read ({err.strerror})") from None
    try:
        return yaml.load(text, Loader=_SAFE_LOADER)
    except yaml.YAMLError as err:
        mark = getattr(err, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        problem = getattr(err, "problem", None) or str(err).splitlines()[0]
        raise ValueError(f"{path}: not valid YAML{where}: {problem}") from None


def _value(hint, value):
    """``value`` (raw YAML, checked) as the type ``hint`` names: tuples for tuple[X, ...], frozen
    dataclasses built field by field."""
    inner = _optional_inner(hint)
    if inner is not None:
        return None if value is None else _value(inner, value)
    if dc.is_dataclass(hint):
        return build(hint, value)
    origin = typing.get_origin(hint)
    if origin in (list, tuple):
        items = [_value(typing.get_args(hint)[0], v) for v in value]
        return tuple(items) if origin is tuple else items
    if origin is dict:
        return {k: _value(typing.get_args(hint)[1], v) for k, v in value.items()}
    if hint is float:
        return number("value", value)
    return value


def build(schema: type, raw: dict):
    """An instance of the dataclass ``schema`` from a raw mapping that :func:`check_mapping`
    accepted: the fields it gives, the rest at their defaults."""
    hints = typing.get_type_hints(schema)
    return schema(**{f.name: _value(hints[f.name], raw[f.name]) for f in dc.fields(schema)
                     if f.metadata.get("yaml", True) and f.name in raw})


def raw_of(value):
    """A dataclass tree as the raw YAML it would be read from (mappings, lists and scalars; the
    fields not read from a file left out): :func:`build` of it gives it back."""
    if dc.is_dataclass(value):
        return {f.name: raw_of(getattr(value, f.name)) for f in dc.fields(value) if f.metadata.get("yaml", True)}
    if isinstance(value, (list, tuple)):
        return [raw_of(v) for v in value]
    if isinstance(value, dict):
        return {k: raw_of(v) for k, v in value.items()}
    return value


def rebuild(value, overrides: dict):
    """The frozen dataclass tree ``value`` with ``overrides`` (see :func:`apply_overrides`) set:
    a new tree, checked against its schema like a file."""
    raw = apply_overrides(raw_of(value), overrides)
    check_mapping(type(value), raw)
    return build(type(value), raw)


def is_frozen(schema: type) -> bool:
    """Whether ``schema`` is a frozen dataclass."""
    return dc.is_dataclass(schema) and schema.__dataclass_params__.frozen


def blamed(where: str, message: str, overrides: dict | None) -> str:
    """``where`` (the scenario file), and the override that set the field an error ``message``
    names when one did (the file is not then to blame)."""
    for key, value in (overrides or {}).items():
        if message.startswith(key) and message[len(key):len(key) + 1] in (" ", "[", ".", ":", ""):
            shown = json.dumps(value)
            return f"{where} with the override {key}" + (f"={shown}" if len(shown) <= 40 else "")
    return where


def load_typed(schema: type, path: str | Path, what: str = "file", overrides: dict | None = None):
    """Load the YAML file ``path`` into the dataclass ``schema``, with ``overrides`` (see
    :func:`apply_overrides`) applied first.

    Raises:
        ValueError: ``"<path>: <field> ..."`` for a missing file, bad YAML, or a missing,
            unknown or ill-typed field.
    """
    path = Path(path)
    raw = read_yaml(path, what)
    try:
        if overrides:
            if not isinstance(raw, dict):
                raise ValueError(f"the file must be a mapping of fields, got {raw!r}")
            raw = apply_overrides(raw, overrides)
        check_mapping(schema, raw)
    except ValueError as err:
        raise ValueError(f"{blamed(str(path), str(err), overrides)}: {err}") from None
    if is_frozen(schema):
        return build(schema, raw if raw is not None else {})
    if not overrides:
        return yaml_load_typed(schema=schema, filename=str(path), allow_schema_with_no_yaml=True)
    return yaml_load_typed(schema=schema, data=yaml.safe_dump(raw), allow_schema_with_no_yaml=True)
