"""Validate loaded YAML data as a pydantic model, with ``file:line:col: field: ...`` errors.

Reading (:mod:`gsscli.configs.reader`) ends with plain data and a
:class:`~gsscli.configs.reader.NodeIndex`; validation begins here.
"""

from __future__ import annotations

import difflib
from collections.abc import Sequence
from pathlib import Path
from typing import Any, TypeVar, get_args

from pydantic import BaseModel, ValidationError

from gsscli.configs.located import (
    LocatedError,
    ReferencedFileError,
    clip,
    require_mapping,
    where,
)
from gsscli.configs.reader import FieldPath, NodeIndex, Position, load_yaml, shown
from gsscli.errors import ConfigError

__all__ = ["load_model", "validate_model"]

M = TypeVar("M", bound=BaseModel)
MAX_SHOWN_ERRORS = 5
MAX_MESSAGE_CHARS = 400


def _submodels(annotation: Any) -> list[type[BaseModel]]:
    """Return the pydantic models an annotation can hold (through Optional, list, dict, ...)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    return [m for arg in get_args(annotation) for m in _submodels(arg)]


def _keys_at(model: type[BaseModel], loc: Sequence[str | int]) -> list[str]:
    """Best effort: the keys accepted at ``loc`` (a pydantic error loc) below ``model``."""
    models = [model]
    for item in loc:
        if isinstance(item, int):
            continue  # a list index: `models` already holds the element type
        inner = [sub for m in models for name, field in m.model_fields.items()
                 if item in (name, field.alias) for sub in _submodels(field.annotation)]
        # Not a field: a dict key, a union tag or a validator name; a model name
        # (pydantic's tag for a plain union) narrows the candidates.
        models = inner or [m for m in models if m.__name__ == item] or models
    return sorted({field.alias or name for m in models for name, field in m.model_fields.items()})


def _walk(data: Any, loc: Sequence[str | int], keep_from: int) -> tuple[FieldPath, FieldPath]:
    """Split a pydantic loc into the path shown to the user and the path in ``data``.

    Items of ``loc`` from ``keep_from`` on are shown even when ``data`` lacks them
    (a missing key, or the key a :class:`LocatedError` blames).
    """
    shown_loc: list[str | int] = []
    found: list[str | int] = []
    current, inside = data, True
    for i, item in enumerate(loc):
        if inside and isinstance(current, dict) and isinstance(item, str) and item in current:
            current = current[item]
        elif inside and isinstance(current, list) and isinstance(item, int) \
                and 0 <= item < len(current):
            current = current[item]
        elif inside and isinstance(current, list) and isinstance(item, str) \
                and i + 1 < len(loc) and isinstance(loc[i + 1], int):
            shown_loc.append(item)  # a shorthand list for a mapping: `[A, B]` for `teams:`
            continue
        else:  # union tags and model names are not in the file, but a missing key is the news
            if i >= keep_from:
                shown_loc.append(item)
                inside = False
            continue
        shown_loc.append(item)
        found.append(item)
    return tuple(shown_loc), tuple(found)


def _value_at(data: Any, path: FieldPath) -> Any:
    for item in path:
        data = data[item]
    return data


def _error_lines(model: type[BaseModel], err: Any, data: Any, name: str | None,
                 index: NodeIndex | None) -> tuple[Position | None, list[str]]:
    """Return the located line(s) of one pydantic error (several for a bad referenced file)."""
    loc, err_type, message = tuple(err["loc"]), err["type"], err["msg"]
    cause = (err.get("ctx") or {}).get("error")
    keep_from = len(loc) - 1 if err_type == "missing" else len(loc)
    if isinstance(cause, LocatedError):  # a cross-field rule blames a key below ``loc``
        loc, keep_from = (*loc, *cause.loc), len(loc)
    shown_loc, found = _walk(data, loc, keep_from)
    pos = None
    if index is not None:
        pos = (index.locate_key(found) if err_type == "extra_forbidden" else None) \
            or index.nearest(found)
    prefix = where(name, pos, shown_loc)
    if isinstance(cause, ReferencedFileError):
        return pos, [prefix + cause.head(), *cause.lines]
    if err_type == "extra_forbidden":
        allowed = _keys_at(model, loc[:-1])
        close = difflib.get_close_matches(str(loc[-1])[:200], allowed, n=1)
        message = (f"unknown key, did you mean '{close[0]}'?" if close
                   else "unknown key" + (f"; allowed: {', '.join(allowed)}" if allowed else ""))
    elif err_type in ("value_error", "assertion_error"):
        message = message.split(", ", 1)[-1]  # drop pydantic's "Value error, " prefix
    message = clip(message, MAX_MESSAGE_CHARS)  # a validator may echo a huge value
    if err_type not in ("missing", "extra_forbidden"):
        if isinstance(cause, LocatedError):
            got = shown(_value_at(data, found)) if found == shown_loc else None
        else:  # a whole mapping is where the line points; echoing it says nothing
            got = None if isinstance(err.get("input"), dict) else shown(err.get("input"))
        message += f" (got {got})" if got is not None else ""
    return pos, [prefix + message]


def validate_model(model: type[M], data: Any, *, path: str | Path | None,
                   index: NodeIndex | None, context: dict[str, Any] | None = None) -> M:
    """Validate ``data`` as ``model``, reporting failures as ``file:line:col: field: ...``.

    ``path`` and ``index`` (from :func:`load_yaml`) serve only the messages;
    ``context`` is passed to pydantic validators.

    Raises
    ------
    ConfigError
        One line per error in file order, at most five, then a count of the rest.
    """
    try:
        return model.model_validate(data, context=context)
    except ValidationError as exc:
        name = None if path is None else str(path)
        errors = exc.errors(include_url=False)
        located = [_error_lines(model, err, data, name, index) for err in errors]
        # Users read files top-down; pydantic reports in field order. Stable sort.
        located.sort(key=lambda item: item[0] or (1 << 62, 0))
        lines = [line for _, group in located[:MAX_SHOWN_ERRORS] for line in group]
        if (extra := len(errors) - MAX_SHOWN_ERRORS) > 0:
            lines.append(f"... and {extra} more error{'s' if extra > 1 else ''}")
        raise ConfigError(lines, path=name) from exc


def load_model(model: type[M], path: str | Path, *, context: dict[str, Any] | None = None) -> M:
    """Load a YAML file whose top level is a mapping and validate it as ``model``.

    Raises
    ------
    ConfigError
        For any problem with the file or its contents.
    """
    data, index = load_yaml(path)
    require_mapping(data, path, index)
    return validate_model(model, data, path=path, index=index, context=context)
