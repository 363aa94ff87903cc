"""Config files that name other config files: resolving and preloading the references.

A match or tournament config may give a sub-config (``field``, a team's ``kicks``, …)
as a path, relative to the file that names it. Before validation those strings are
replaced by the loaded models, so that a missing file is reported at the line that
names it (``file:line:col: teams[1].kicks: no such file …``) and an error inside it
names that file.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, TypeAlias

from pydantic import BaseModel

from gsscli.configs.models import KickTable, RobotConfig
from gsscli.configs.reader import NodeIndex, load_yaml
from gsscli.configs.validation import load_model
from gsscli.errors import ConfigError

Loc: TypeAlias = tuple[str | int, ...]
Slot: TypeAlias = tuple[Loc, type[BaseModel]]


def dotted(loc: Loc) -> str:
    """``("teams", 1, "kicks")`` → ``teams[1].kicks``."""
    return "".join(f"[{k}]" if isinstance(k, int) else f".{k}" for k in loc).lstrip(".")


def referenced_file(path: Path, index: NodeIndex, loc: Loc, value: str) -> Path:
    """The file that ``value`` (found at ``loc`` of the config ``path``) names.

    Raises
    ------
    ConfigError
        At the line of ``loc`` when there is no such file.
    """
    target = Path(value).expanduser()
    target = target if target.is_absolute() else path.parent / target
    if not target.is_file():
        line, col = index.locate(loc) or (1, 1)
        raise ConfigError(f"{path}:{line}:{col}: {dotted(loc)}: no such file '{value}' "
                          f"(looked for {target})", path=path)
    return target


def team_slots(data: dict[str, Any]) -> list[Slot]:
    """The places where the teams of ``data["teams"]`` may name a kick table or a robot."""
    slots: list[Slot] = []
    teams = data.get("teams")
    if isinstance(teams, list):
        for i, team in enumerate(teams):
            if isinstance(team, dict):
                slots += [(("teams", i, "kicks"), KickTable), (("teams", i, "robot"), RobotConfig)]
    return slots


def preload(data: dict[str, Any], path: Path, index: NodeIndex, slots: list[Slot]) -> None:
    """Replace every path string found at one of ``slots`` by its loaded model (in place)."""
    for loc, model in slots:
        parent: Any = data
        for key in loc[:-1]:
            parent = parent[key]
        value = parent.get(loc[-1])
        if isinstance(value, str):
            parent[loc[-1]] = load_model(model, referenced_file(path, index, loc, value))


def load_mapping(path: Path) -> tuple[dict[str, Any], NodeIndex]:
    """A YAML file whose top level must be a mapping, with its node index."""
    data, index = load_yaml(path)
    if not isinstance(data, dict):
        raise ConfigError(f"{path}:1:1: expected a mapping of keys at the top level", path=path)
    return data, index
