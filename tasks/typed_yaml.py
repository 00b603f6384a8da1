"""Typed YAML loading with errors that name the offending field (scenarios and tasks).

Drake's ``yaml_load_typed`` rejects unknown keys by name but reports a value of the wrong
type only by the conversion that failed; :func:`explain` and :func:`type_error` find the
field. :func:`resolve_extends` lets a file be a variant of another (``extends: NAME``).
"""

from pathlib import Path

import yaml


def bad_leaf(raw, default, prefix: str = "") -> str | None:
    """The first YAML value whose type does not match the default's (for messages)."""
    if isinstance(raw, dict):
        for key, value in raw.items():
            child = getattr(default, key, None)
            if child is None:
                continue
            found = bad_leaf(value, child, f"{prefix}{key}.")
            if found:
                return found
        return None
    if isinstance(default, bool):
        ok = isinstance(raw, bool)
    elif isinstance(default, (int, float)):
        ok = isinstance(raw, (int, float)) and not isinstance(raw, bool)
    elif isinstance(default, str):
        ok = isinstance(raw, str)
    elif isinstance(default, list):
        ok = isinstance(raw, list)
    else:
        ok = True
    return None if ok else f"{prefix[:-1]} = {raw!r} (expected {type(default).__name__})"


def explain(error: Exception, text: str, default) -> str:
    """``error`` of loading ``text`` into ``default``'s schema, naming the field if it can."""
    try:
        raw = yaml.safe_load(text)
    except yaml.YAMLError:
        return str(error)
    where = bad_leaf(raw, default) if isinstance(raw, dict) else None
    return f"bad value for field {where}: {error}" if where else str(error)


def type_error(raw, tp, prefix: str = "") -> str | None:
    """The first value of ``raw`` (parsed YAML) whose type the annotation ``tp`` (a
    dataclass, ``list[X]``, ``dict[str, X]``, ``X | None``, a scalar) does not admit, as
    ``field = value: expected ...``; None if all admit. Unknown keys are left to the loader."""
    import dataclasses as dc
    import types
    import typing

    origin, args = typing.get_origin(tp), typing.get_args(tp)
    where = prefix or "the document"

    def wrong(expected: str) -> str:
        return f"{where} = {raw!r}: expected {expected}"

    if dc.is_dataclass(tp):
        if not isinstance(raw, dict):
            return wrong("a mapping")
        hints = typing.get_type_hints(tp)
        for key, value in raw.items():
            if key in hints:
                found = type_error(value, hints[key], f"{prefix}.{key}" if prefix else key)
                if found:
                    return found
        return None
    if origin in (typing.Union, types.UnionType):
        if raw is None and type(None) in args:
            return None
        errors = [type_error(raw, a, prefix) for a in args if a is not type(None)]
        return None if any(e is None for e in errors) else errors[0]
    if origin is list:
        if not isinstance(raw, list):
            return wrong("a list")
        return next((e for i, x in enumerate(raw)
                     if (e := type_error(x, args[0] if args else object, f"{prefix}[{i}]"))),
                    None)
    if origin is dict:
        if not isinstance(raw, dict):
            return wrong("a mapping")
        return next((e for k, v in raw.items()
                     if (e := type_error(v, args[1] if len(args) > 1 else object,
                                         f"{prefix}.{k}"))), None)
    checks = {bool: (lambda v: isinstance(v, bool), "true or false"),
              int: (lambda v: isinstance(v, int) and not isinstance(v, bool), "an integer"),
              float: (lambda v: isinstance(v, int | float) and not isinstance(v, bool),
                      "a number"),
              str: (lambda v: isinstance(v, str), "a string")}
    if tp in checks and not checks[tp][0](raw):
        return wrong(checks[tp][1])
    return None


def _merge(base: dict, over: dict) -> dict:
    """``over`` on top of ``base``: mappings merge key by key, anything else replaces."""
    out = dict(base)
    for key, value in over.items():
        out[key] = _merge(out[key], value) if isinstance(value, dict) and \
            isinstance(out.get(key), dict) else value
    return out


def resolve_extends(path: Path, text: str | None = None, seen: tuple = ()) -> str:
    """The YAML text of ``path`` with its ``extends: NAME`` resolved: the file
    ``NAME.yaml`` beside it (itself resolved), overridden key by key by this file's keys.
    A file without ``extends`` comes back as it is. Errors name the file."""
    path = Path(path)
    text = path.read_text() if text is None else text
    raw = yaml.safe_load(text)
    if not isinstance(raw, dict) or "extends" not in raw:
        return text
    name = raw.pop("extends")
    base = path.with_name(f"{name}.yaml")
    if not isinstance(name, str) or not base.is_file():
        raise ValueError(f"{path}: extends = {name!r}: no {base.name} beside it")
    if base.resolve() in seen or base.resolve() == path.resolve():
        raise ValueError(f"{path}: extends = {name!r}: a cycle")
    merged = _merge(yaml.safe_load(resolve_extends(base, seen=(*seen, path.resolve()))), raw)
    return yaml.safe_dump(merged, sort_keys=False)
