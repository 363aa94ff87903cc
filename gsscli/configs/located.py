"""Where in a config file a problem is: field paths, ``file:line:col`` prefixes, located errors.

Every config error line reads ``file:line:col: field.path[i]: message``. This module
owns that prefix (:func:`field_path`, :func:`where`), the one check that a file's
top level is a mapping (:func:`require_mapping`), and the errors a pydantic
validator raises to say *where* a cross-field problem is (:class:`LocatedError`) or
that a referenced file is bad (:class:`ReferencedFileError`); validation turns both
into located lines.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from gsscli.configs.reader import FieldPath, NodeIndex, Position
from gsscli.errors import ConfigError

__all__ = [
    "LocatedError", "ReferencedFileError", "clip", "field_path", "kind_of", "require_mapping",
    "where",
]

MAX_KEY_CHARS = 60  # a key echoed in a message is cut to this many characters
MAX_NAME_CHARS = 240  # and a file name to this many


def clip(text: str, limit: int = MAX_KEY_CHARS) -> str:
    """``text`` cut to ``limit`` characters (with ``...``), so a huge input stays a short line."""
    return text if len(text) <= limit else text[: limit - 3] + "..."


def field_path(loc: Sequence[str | int]) -> str:
    """``("teams", 1, "kicks")`` → ``teams[1].kicks`` (each key bounded in length)."""
    return "".join(f"[{k}]" if isinstance(k, int) else f".{clip(str(k))}" for k in loc).lstrip(".")


def where(path: str | Path | None, pos: Position | None, loc: Sequence[str | int] = ()) -> str:
    """``file:line:col: field.path: `` — the prefix of an error line (parts may be absent)."""
    place = ":".join([*([str(path)] if path else []), *(map(str, pos) if pos else [])])
    field = field_path(loc)
    return "".join([f"{place}: " if place else "", f"{field}: " if field else ""])


def kind_of(value: Any) -> str:
    """Say what a YAML value is, in a user's words: ``a mapping``, ``a list``, ``a number`` …."""
    kinds = {dict: "a mapping", list: "a list", str: "a string", bool: "true/false",
             int: "a number", float: "a number", type(None): "null"}
    return kinds.get(type(value), f"a {type(value).__name__}")


def require_mapping(data: Any, path: str | Path | None, index: NodeIndex | None) -> dict[str, Any]:
    """Return ``data`` if it is a mapping, else raise the ConfigError every config kind gives.

    Raises
    ------
    ConfigError
        ``file:1:1: expected a mapping of keys at the top level, got a list``.
    """
    if isinstance(data, dict):
        return data
    pos = (index.locate(()) if index is not None else None) or ((1, 1) if path else None)
    raise ConfigError(f"{where(path, pos)}expected a mapping of keys at the top level, "
                      f"got {kind_of(data)}", path=None if path is None else str(path))


class LocatedError(ValueError):
    """A validator's error at a key below the value it validates.

    A model validator that checks several fields raises it with ``loc``, the path
    (keys and list indices) of the value to blame, relative to the model; the error
    line then points at that key instead of at the whole document.
    """

    def __init__(self, message: str, loc: Sequence[str | int]) -> None:
        super().__init__(message)
        self.loc: FieldPath = tuple(loc)


class ReferencedFileError(ValueError):
    """A sub-config given as a file name could not be loaded.

    ``value`` is the name as written, ``lines`` the referenced file's own error
    lines, ``missing`` whether there is no file of that name at all.
    """

    def __init__(self, value: str, lines: Sequence[str], *, missing: bool) -> None:
        self.value, self.lines, self.missing = value, list(lines), missing
        super().__init__("\n".join([self.head(), *self.lines]))

    def head(self) -> str:
        """Return what the referencing line says.

        That is ``no such file 'x.yaml'`` or ``in the referenced …``.
        """
        name = clip(self.value, MAX_NAME_CHARS)
        return f"no such file '{name}':" if self.missing else f"in the referenced file '{name}':"
