"""A sub-config given as a path or inline: the one mechanism every config kind uses.

A situation, match or tournament config may give a sub-config (``field``, a team's
``kicks``, a whole team, …) either inline, as a mapping, or as a file name relative
to the file that names it. Annotate such a field ``Ref[Model]``: during validation a
string is loaded as ``Model`` from the file it names (relative to the validation
context's ``base_dir``, else the working directory), and a mapping or an instance is
validated as usual. Paths inside a referenced file are relative to *that* file.

A bad reference is reported at the key that names it, followed by the referenced
file's own ``file:line:col`` lines::

    match.yaml:5:12: teams[0].robot: in the referenced file 'robot.yaml':
    /abs/robot.yaml:1:12: speed_m_s: Input should be greater than 0 (got -1)
"""

from __future__ import annotations

import functools
from pathlib import Path
from typing import Annotated, Any, TypeVar

from pydantic import BaseModel, GetCoreSchemaHandler, ValidationInfo
from pydantic_core import CoreSchema, core_schema

from gsscli.configs.located import ReferencedFileError
from gsscli.configs.validation import load_model
from gsscli.errors import ConfigError

__all__ = ["Ref", "base_context", "resolve_path"]

M = TypeVar("M", bound=BaseModel)

MAX_PATH_CHARS = 4096  # PATH_MAX on Linux; a longer string is not a file name


def resolve_path(value: str, base_dir: str | Path | None) -> Path:
    """Return the file ``value`` names: ``~`` expanded, relative to ``base_dir`` when given."""
    target = Path(value).expanduser()
    return target if target.is_absolute() or base_dir is None else Path(base_dir) / target


def base_context(path: str | Path | None) -> dict[str, Any]:
    """Return the validation context under which file names in ``path`` resolve next to it."""
    return {"base_dir": str(Path(path).parent if path is not None else Path("."))}


def _exists(path: Path) -> bool:
    try:
        return path.exists()
    except (OSError, ValueError):
        return False


def _load(model: type[BaseModel], value: Any, info: ValidationInfo) -> Any:
    """Read a string as the name of a YAML file holding ``model``; leave anything else to it."""
    if not isinstance(value, str):
        return value
    if not value.strip():
        raise ValueError("empty path; give a file name relative to this file, "
                         "or an inline mapping")
    if len(value) > MAX_PATH_CHARS or "\0" in value:
        raise ValueError(f"not a file name ({len(value)} characters"
                         f"{', with a NUL character' if chr(0) in value else ''})")
    context = dict(info.context or {})
    target = resolve_path(value, context.get("base_dir"))
    try:
        return load_model(model, target, context={**context, **base_context(target)})
    except ConfigError as err:
        raise ReferencedFileError(value, err.lines, missing=not _exists(target)) from None


class _FromFile:
    """Pydantic marker: the annotated model may also be given as a file name."""

    def __get_pydantic_core_schema__(self, source: Any, handler: GetCoreSchemaHandler
                                     ) -> CoreSchema:
        return core_schema.with_info_before_validator_function(
            functools.partial(_load, source), handler(source))

    def __repr__(self) -> str:
        return "FromFile"


Ref = Annotated[M, _FromFile()]
"""``Ref[Model]``: a ``Model`` given inline or as the name of a YAML file holding one."""
