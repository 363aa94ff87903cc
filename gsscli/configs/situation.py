"""Situation files: one game situation to score or decide (``spec/gss.md``, "Situation files").

A situation names the ball, the own robots (attacking +x), the opponents, which own
robot holds the ball and for how long, and optionally the configs to use — each
either a path (relative to the situation file) or an inline mapping. Anything not
given comes from the shipped defaults, which are the paper's values.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, TypeVar

import numpy as np
import numpy.typing as npt
from pydantic import BaseModel, BeforeValidator, Field

from gsscli.configs.located import field_path, require_mapping, where
from gsscli.configs.models import (
    FieldConfig,
    KickTable,
    ModelParams,
    RefereeConfig,
    RobotConfig,
    Strict,
    default_kick_table,
)
from gsscli.configs.perception import Uncertainty
from gsscli.configs.reader import FieldPath, NodeIndex, load_yaml
from gsscli.configs.references import Ref, base_context
from gsscli.configs.validation import validate_model
from gsscli.errors import ConfigError

M = TypeVar("M", bound=BaseModel)
FloatArray = npt.NDArray[np.float64]

# At most this many robots a team: the league plays 4, the simulator may try more.
MAX_ROBOTS = 11
# Robot centres closer than this are "on one spot": the model's directions between
# them are undefined (docs/model.md, "Situations the model refuses or warns about").
SAME_SPOT_M = 0.001


def _no_bool(v: Any) -> Any:
    # YAML 1.1 reads `yes`/`on` as true; pydantic would take it for 1.0.
    if isinstance(v, bool):
        raise ValueError("expected a number, got a boolean")
    return v


StrictNumber = Annotated[float, BeforeValidator(_no_bool)]


class Ball(Strict):
    """The ball's position (m), in the own frame."""

    x: StrictNumber
    y: StrictNumber


class Pose(Strict):
    """A robot's position (m) and heading (degrees), in the own frame."""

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
    field: Ref[FieldConfig] | None = None
    referee: Ref[RefereeConfig] | None = None
    robot: Ref[RobotConfig] | None = None
    model: Ref[ModelParams] | None = None
    kicks: Ref[KickTable] | None = None
    kicks_opp: Ref[KickTable] | None = None
    uncertainty: Uncertainty | None = None


@dataclass(frozen=True)
class SituationSpec:
    """A validated situation file with its config references resolved.

    ball : (2,); own : (n, 3); opponents : (m, 3), in the own frame (m, rad); holder :
    index into ``own`` or None. :class:`gsscli.model.situation.Situation` turns it
    into the model's view (the team's model context). ``warnings`` are located lines
    about a placement the model accepts but that is physically doubtful.
    ``uncertainty``: the perception noise to average scores and decisions over.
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
    warnings: tuple[str, ...] = ()
    uncertainty: Uncertainty | None = None


def _given(value: M | None, default: M) -> M:
    return default if value is None else value


def _poses(items: list[Pose]) -> FloatArray:
    return np.array([[p.x, p.y, math.radians(p.theta_deg)] for p in items], dtype=np.float64)


_Robots = list[tuple[FieldPath, float, float]]
_At = Callable[[FieldPath], str]


def _check_placement(
    raw: SituationFile, fld: FieldConfig, robot: RobotConfig, params: ModelParams,
    path: str | None, index: NodeIndex | None,
) -> list[str]:
    """Check the cross-file rules and return the warnings.

    The rules: everything on the carpet, a real holder, a sane hold time, no two
    robots on one spot, no ball inside a robot.

    Raises
    ------
    ConfigError
        One located line per broken rule.
    """
    errors: list[str] = []
    warnings: list[str] = []

    def at(loc: FieldPath) -> str:
        return where(path, index.nearest(loc) if index is not None else None, loc)

    robots: _Robots = [
        ((team, i), p.x, p.y) for team in ("own", "opponents")
        for i, p in enumerate(getattr(raw, team))]
    _check_on_carpet(raw, fld, robots, at, errors)
    if raw.holder is not None and raw.holder >= len(raw.own):
        errors.append(f"{at(('holder',))}index {raw.holder} does not exist; "
                      f"allowed: 0 to {len(raw.own) - 1} (an index into `own`)")
    if raw.held_s > params.hold_time_s:
        errors.append(f"{at(('held_s',))}{raw.held_s:g} s exceeds the holding "
                      f"limit T_hold = {params.hold_time_s:g} s")
    _check_spacing(robots, robot.radius_m, at, errors, warnings)
    _check_ball_contact(raw, fld, robots, robot.radius_m, at, errors, warnings)
    if errors:
        raise ConfigError(errors, path=path)
    return warnings


def _check_on_carpet(raw: SituationFile, fld: FieldConfig, robots: _Robots, at: _At,
                     errors: list[str]) -> None:
    """Append an error for the ball and each robot off the field plus its border (m)."""
    hx = fld.half_length + fld.border_end_m
    hy = fld.half_width + fld.border_side_m
    allowed = f"allowed: |x| ≤ {hx:g} m, |y| ≤ {hy:g} m (field plus carpet border)"
    for loc, x, y in [(("ball",), raw.ball.x, raw.ball.y), *robots]:
        if not (abs(x) <= hx and abs(y) <= hy):
            what = "the ball" if loc == ("ball",) else "robot"
            errors.append(f"{at(loc)}{what} at ({x:g}, {y:g}) is off the carpet; {allowed}")


def _check_spacing(robots: _Robots, r: float, at: _At, errors: list[str],
                   warnings: list[str]) -> None:
    """Append an error for two robots on one spot, a warning for two overlapping.

    ``r`` is the robot radius (m).
    """
    for j, (loc, x, y) in enumerate(robots):
        for other, ox, oy in robots[:j]:
            d = math.hypot(x - ox, y - oy)
            if d < SAME_SPOT_M:
                errors.append(f"{at(loc)}this robot is on the same spot as "
                              f"{field_path(other)} ({d * 1000:.2g} mm "
                              "apart); the model is undefined for robots on one spot")
            elif d < 2 * r:
                warnings.append(f"{at(loc)}this robot overlaps "
                                f"{field_path(other)} ({d:.3g} m apart, "
                                f"less than 2 × radius_m = {2 * r:g} m)")


def _check_ball_contact(raw: SituationFile, fld: FieldConfig, robots: _Robots, r: float,
                        at: _At, errors: list[str], warnings: list[str]) -> None:
    """Append an error for a ball inside a robot, a warning for a holder far from it.

    ``r`` is the robot radius (m).
    """
    # A ball in a goal decides the segment (eq. 4), whoever "holds" it.
    in_goal = abs(raw.ball.x) > fld.half_length and abs(raw.ball.y) < fld.half_goal
    holder = ("own", raw.holder) if raw.holder is not None and raw.holder < len(raw.own) \
        else None
    for loc, x, y in robots:
        d = math.hypot(raw.ball.x - x, raw.ball.y - y)
        if d < r / 2:
            errors.append(f"{at(('ball',))}the ball is inside {field_path(loc)}, {d:.3g} m "
                          f"from its centre (less than radius_m / 2 = {r / 2:g} m); a robot "
                          "has the ball at its front, about radius_m from its centre")
        elif loc == holder and d > 2 * r and not in_goal:
            warnings.append(f"{at(('holder',))}the holder {field_path(loc)} is {d:.3g} m "
                            "from the ball; a robot holds the ball at its front (within "
                            f"2 × radius_m = {2 * r:g} m)")


def situation_spec(
    data: Any, *, path: str | Path | None = None, index: NodeIndex | None = None,
    base_dir: Path | None = None,
) -> SituationSpec:
    """Validate plain data as a situation and load the configs it names.

    File names in it are relative to ``base_dir`` (default: the directory of ``path``,
    else the working directory).
    """
    require_mapping(data, path, index)
    context = base_context(path) if base_dir is None else {"base_dir": str(base_dir)}
    raw = validate_model(SituationFile, data, path=path, index=index, context=context)
    spath = None if path is None else str(path)
    fld = _given(raw.field, FieldConfig())
    robot = _given(raw.robot, RobotConfig())
    params = _given(raw.model, ModelParams())
    kicks = _given(raw.kicks, default_kick_table())
    warnings = _check_placement(raw, fld, robot, params, spath, index)
    name = raw.name or (Path(path).stem if path else "situation")
    return SituationSpec(
        ball=np.array([raw.ball.x, raw.ball.y], dtype=np.float64),
        own=_poses(raw.own),
        opponents=_poses(raw.opponents),
        holder=raw.holder,
        held_s=raw.held_s,
        field=fld, referee=_given(raw.referee, RefereeConfig()), robot=robot, params=params,
        kicks=kicks, kicks_opp=_given(raw.kicks_opp, kicks),
        name=name,
        description=raw.description,
        path=spath,
        warnings=tuple(warnings),
        uncertainty=raw.uncertainty,
    )


def read_situation(path: str | Path) -> SituationSpec:
    """Load and resolve a situation file (ConfigError on any user error)."""
    data, index = load_yaml(path)
    return situation_spec(data, path=str(path), index=index)
