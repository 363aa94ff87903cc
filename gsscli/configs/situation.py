"""Situation files: one game situation to score or decide (``spec/gss.md``, "Situation files").

A situation names the ball, the own robots (attacking +x), the opponents, which own
robot holds the ball and for how long, and optionally the configs to use — each
either a path (relative to the situation file) or an inline mapping. Anything not
given comes from the shipped defaults, which are the paper's values.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, TypeVar

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, BeforeValidator, Discriminator, Field, Tag

from gsscli.configs.models import (
    FieldConfig,
    KickTable,
    ModelParams,
    RefereeConfig,
    RobotConfig,
    Strict,
    default_kick_table,
)
from gsscli.configs.reader import NodeIndex, load_yaml
from gsscli.configs.validation import load_model, validate_model
from gsscli.errors import ConfigError

M = TypeVar("M", bound=BaseModel)
FloatArray = npt.NDArray[np.float64]

# At most this many robots a team: the league plays 4, the simulator may try more.
MAX_ROBOTS = 11


def _no_bool(v: Any) -> Any:
    # YAML 1.1 reads `yes`/`on` as true; pydantic would take it for 1.0.
    if isinstance(v, bool):
        raise ValueError("expected a number, got a boolean")
    return v


StrictNumber = Annotated[float, BeforeValidator(_no_bool)]


def _ref_kind(v: Any) -> str:
    return "path" if isinstance(v, str) else "inline"


def Ref(model: type[M]) -> Any:
    """A config given as a path (str, relative to the file) or inline as ``model``.

    The callable discriminator makes pydantic report only the errors of the form the
    user chose, not of both.
    """
    return Annotated[
        Annotated[str, Tag("path")] | Annotated[model, Tag("inline")],
        Discriminator(_ref_kind),
    ]


class Ball(Strict):
    x: StrictNumber
    y: StrictNumber


class Pose(Strict):
    x: StrictNumber
    y: StrictNumber
    theta_deg: StrictNumber = 0.0


class SituationFile(Strict):
    """The YAML schema of a situation file."""

    name: str | None = None
    description: str | None = None
    ball: Ball
    own: Annotated[list[Pose], Field(min_length=1, max_length=MAX_ROBOTS)]
    opponents: Annotated[list[Pose], Field(min_length=1, max_length=MAX_ROBOTS)]
    holder: Annotated[int, Field(ge=0, strict=True)] | None = None
    held_s: Annotated[float, Field(ge=0)] = 0.0
    field: Ref(FieldConfig) | None = None  # type: ignore[valid-type]
    referee: Ref(RefereeConfig) | None = None  # type: ignore[valid-type]
    robot: Ref(RobotConfig) | None = None  # type: ignore[valid-type]
    model: Ref(ModelParams) | None = None  # type: ignore[valid-type]
    kicks: Ref(KickTable) | None = None  # type: ignore[valid-type]
    kicks_opp: Ref(KickTable) | None = None  # type: ignore[valid-type]


@dataclass(frozen=True)
class SituationSpec:
    """A validated situation file with its config references resolved.

    ball : (2,); own : (n, 3); opponents : (m, 3), in the own frame (m, rad); holder :
    index into ``own`` or None. :class:`gsscli.model.situation.Situation` turns it
    into the model's view (the team's model context).
    """

    ball: FloatArray
    own: FloatArray
    opponents: FloatArray
    holder: int | None
    held_s: float
    field: FieldConfig
    referee: RefereeConfig
    robot: RobotConfig
    params: ModelParams
    kicks: KickTable
    kicks_opp: KickTable
    name: str
    description: str | None = None
    path: str | None = None


def _poses(items: list[Pose]) -> FloatArray:
    return np.array([[p.x, p.y, math.radians(p.theta_deg)] for p in items], dtype=np.float64)


def _resolve(value: Any, model: type[M], base: Path, default: M, key: str,
             path: str | None, index: NodeIndex | None) -> M:
    """A referenced (path) or inline config; errors in a referenced file also name the
    situation file and the key that points at it."""
    if value is None:
        return default
    if isinstance(value, str):
        if not value.strip():
            raise ConfigError(f"{_where(path, index, (key,))}empty path; give a file name "
                              "relative to this file, or an inline mapping", path=path)
        try:
            return load_model(model, base / value)
        except ConfigError as err:
            head = f"{_where(path, index, (key,))}in the referenced file '{value}':"
            raise ConfigError([head, *err.lines], path=path) from None
    assert isinstance(value, model)
    return value


def _where(path: str | None, index: NodeIndex | None, loc: tuple[str | int, ...]) -> str:
    """``file:line:col: field.path[i]: `` — the prefix of an error line (parts may be absent)."""
    pos = index.nearest(loc) if index is not None else None
    parts = [p for p in (path, *(map(str, pos) if pos else ())) if p]
    where = ":".join(parts)
    field = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in loc).lstrip(".")
    return "".join([f"{where}: " if where else "", f"{field}: " if field else ""])


def _check_placement(
    raw: SituationFile, fld: FieldConfig, robot: RobotConfig, params: ModelParams,
    path: str | None, index: NodeIndex | None,
) -> None:
    """Cross-file rules: everything on the carpet, a real holder, a sane hold time."""
    errors: list[str] = []
    hx = fld.half_length + fld.border_end_m
    hy = fld.half_width + fld.border_side_m
    allowed = f"allowed: |x| ≤ {hx:g} m, |y| ≤ {hy:g} m (field plus carpet border)"

    def check(loc: tuple[str | int, ...], x: float, y: float, what: str) -> None:
        if not (abs(x) <= hx and abs(y) <= hy):
            errors.append(
                f"{_where(path, index, loc)}{what} at ({x:g}, {y:g}) is off the carpet; "
                f"{allowed}"
            )

    check(("ball",), raw.ball.x, raw.ball.y, "the ball")
    for team in ("own", "opponents"):
        for i, p in enumerate(getattr(raw, team)):
            check((team, i), p.x, p.y, "robot")
    if raw.holder is not None and raw.holder >= len(raw.own):
        errors.append(
            f"{_where(path, index, ('holder',))}index {raw.holder} does not exist; "
            f"allowed: 0 to {len(raw.own) - 1} (an index into `own`)"
        )
    if raw.held_s > params.hold_time_s:
        errors.append(
            f"{_where(path, index, ('held_s',))}{raw.held_s:g} s exceeds the holding "
            f"limit T_hold = {params.hold_time_s:g} s"
        )
    if errors:
        raise ConfigError(errors, path=path)


def situation_spec(
    data: Any, *, path: str | Path | None = None, index: NodeIndex | None = None,
    base_dir: Path | None = None,
) -> SituationSpec:
    """Validate plain data as a situation and resolve its config references."""
    if not isinstance(data, dict):
        raise ConfigError(
            f"{path or '<situation>'}: expected a mapping of keys at the top level, "
            f"got {type(data).__name__}", path=None if path is None else str(path)
        )
    raw = validate_model(SituationFile, data, path=path, index=index)
    base = base_dir if base_dir is not None else (Path(path).parent if path else Path("."))
    spath = None if path is None else str(path)
    fld = _resolve(raw.field, FieldConfig, base, FieldConfig(), "field", spath, index)
    referee = _resolve(raw.referee, RefereeConfig, base, RefereeConfig(), "referee", spath,
                       index)
    robot = _resolve(raw.robot, RobotConfig, base, RobotConfig(), "robot", spath, index)
    params = _resolve(raw.model, ModelParams, base, ModelParams(), "model", spath, index)
    kicks = _resolve(raw.kicks, KickTable, base, default_kick_table(), "kicks", spath, index)
    kicks_opp = _resolve(raw.kicks_opp, KickTable, base, kicks, "kicks_opp", spath, index)
    _check_placement(raw, fld, robot, params, spath, index)
    name = raw.name or (Path(path).stem if path else "situation")
    return SituationSpec(
        ball=np.array([raw.ball.x, raw.ball.y], dtype=np.float64),
        own=_poses(raw.own),
        opponents=_poses(raw.opponents),
        holder=raw.holder,
        held_s=raw.held_s,
        field=fld, referee=referee, robot=robot, params=params, kicks=kicks,
        kicks_opp=kicks_opp,
        name=name,
        description=raw.description,
        path=spath,
    )


def read_situation(path: str | Path) -> SituationSpec:
    """Load and resolve a situation file (ConfigError on any user error)."""
    data, index = load_yaml(path)
    return situation_spec(data, path=str(path), index=index)
