"""Validated configuration models: field, referee, robot, model constants, kick tables.

Every model is strict about its keys (an unknown or misspelt key is an error) and
rejects NaN and infinities. Units are in the key names (``_m``, ``_s``, ``_deg``,
``_hz``, ``_m_s``, ``_deg_s``); inside the library everything is metres, seconds and
radians — use the ``*_rad`` properties.

The defaults are the paper's values (Guerrero, Ruiz-del-Solar & Díaz, RoboCup 2007)
and the RoboCup 2006 Four-Legged League field (``../shared/spec/rules.md``); the
shipped files under ``configs/`` and ``kick_tables/`` repeat them and a test keeps
them equal.
"""

from __future__ import annotations

import math
import types
from typing import Annotated, Any, ClassVar, Literal, Union, get_args, get_origin

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationInfo,
    field_validator,
    model_validator,
)
from pydantic_core import PydanticCustomError

from gsscli.configs.located import LocatedError
from gsscli.configs.omit import OmitDefaults

# Largest decision grid we agree to allocate: a point costs about 200 bytes at the
# peak of one decision (measured), plus the angular filter kernels, kicks × headings²
# × 8 bytes, which the memory budget counts (gsscli/sim/budget.py).
MAX_GRID_POINTS = 200_000
# The Monte Carlo filter costs about 280 bytes per sample (grid points × mc_samples)
# at its peak (measured): 2,000,000 samples stay under a gigabyte.
MAX_MC_FILTER_SAMPLES = 2_000_000

# Physical limits (docs/simulator.md, "Limits"): generous for any robot league and
# for human football, small enough that every derived time, distance and score stays
# a finite float.
MAX_FIELD_LENGTH_M = 120.0  # FIFA's longest pitch
MAX_FIELD_WIDTH_M = 90.0  # FIFA's widest pitch
MAX_LENGTH_M = 120.0  # any other distance: nothing is longer than the field
MAX_BALL_RADIUS_M = 0.5
MAX_ROBOT_RADIUS_M = 2.0
MAX_SPEED_M_S = 10.0  # robot speed: MSL robots reach ~4 m/s, a sprinter ~12
MAX_TURN_RATE_DEG_S = 720.0  # 4π rad/s: two turns a second
# Lower limits where a tiny positive value would make a reach time overflow to inf.
MIN_SPEED_M_S = 0.01
MIN_TURN_RATE_DEG_S = 1.0
MAX_BALL_SPEED_M_S = 50.0  # a hard human shot is ~35 m/s
MAX_DECELERATION_M_S2 = 100.0  # ~10 g
MAX_DURATION_S = 3600.0  # any time constant, cooldown or penalty: an hour
MAX_RATE_HZ = 100.0  # the model's rates ν1, ν2
MAX_SEED = 2**63 - 1

# Default work budget of a match or tournament (``budget:``); see docs/simulator.md.
DEFAULT_MAX_STEPS = 100_000_000
DEFAULT_MAX_MEMORY_MB = 1024.0


def _numeric(annotation: Any) -> bool:
    """Tell whether ``annotation`` is a number (int or float).

    ``annotation`` is a field's type, looked through Optional/Union/Annotated; a
    number is neither bool, str nor a model.
    """
    if annotation is bool:
        return False
    if annotation in (int, float):
        return True
    origin = get_origin(annotation)
    if origin is Annotated:
        return _numeric(get_args(annotation)[0])
    if origin in (Union, types.UnionType):
        args = get_args(annotation)
        return bool not in args and any(_numeric(a) for a in args)
    return False


def _element(annotation: Any) -> Any:
    """Return the element type of ``list[X]``/``tuple[X, ...]``/``tuple[X, Y]`` (first), or None."""
    origin = get_origin(annotation)
    if origin is Annotated:
        return _element(get_args(annotation)[0])
    if origin in (list, tuple, set, frozenset):
        args = [a for a in get_args(annotation) if a is not Ellipsis]
        return args[0] if args and all(a == args[0] for a in args) else None
    if origin in (Union, types.UnionType):
        inner = [e for a in get_args(annotation) if (e := _element(a)) is not None]
        return inner[0] if inner else None
    return None


def no_bool(value: Any) -> Any:
    """Refuse a boolean where a number is expected.

    YAML reads ``true``, ``yes`` and ``on`` as booleans and pydantic would take them
    for 1; a config never means that. Use as ``BeforeValidator(no_bool)``; every
    :class:`NumbersOnly` model applies it to its int and float fields by itself.
    """
    if isinstance(value, bool):
        raise PydanticCustomError("number_type", "expected a number, got a boolean")
    return value


#: A float that refuses booleans (for models that are not :class:`NumbersOnly`).
StrictNumber = Annotated[float, BeforeValidator(no_bool)]


class NumbersOnly(BaseModel):
    """Mixin: every int or float field refuses booleans.

    Also inside ``list``/``tuple`` fields and ``Optional``: one rule for every config
    and strategy block, subclasses included, so a new field cannot forget it.
    """

    @field_validator("*", mode="before")
    @classmethod
    def _no_bool_numbers(cls, value: Any, info: ValidationInfo) -> Any:
        field = cls.model_fields.get(info.field_name or "")
        if field is None:
            return value
        if _numeric(field.annotation):
            return no_bool(value)
        element = _element(field.annotation)
        if element is not None and _numeric(element) and isinstance(value, list | tuple):
            for item in value:
                no_bool(item)
        return value


class Strict(NumbersOnly):
    """Base: unknown keys are errors, NaN/inf and booleans-for-numbers rejected.

    Models are immutable.
    """

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True)


#: A length in metres, > 0 (≥ 0 for ``Gap``), at most :data:`MAX_LENGTH_M`.
Length = Annotated[float, Field(gt=0, le=MAX_LENGTH_M)]
Gap = Annotated[float, Field(ge=0, le=MAX_LENGTH_M)]
#: A duration in seconds, > 0 (≥ 0 for ``Wait``), at most :data:`MAX_DURATION_S`.
Duration = Annotated[float, Field(gt=0, le=MAX_DURATION_S)]
Wait = Annotated[float, Field(ge=0, le=MAX_DURATION_S)]
Rate = Annotated[float, Field(ge=0, le=MAX_RATE_HZ)]


class FieldConfig(Strict):
    """Field geometry (RoboCup 2006 Four-Legged League defaults), metres."""

    length_m: Annotated[float, Field(ge=0.5, le=MAX_FIELD_LENGTH_M, description=(
        "0.5 to 120 m (FIFA's longest pitch)"))] = 5.40
    width_m: Annotated[float, Field(ge=0.5, le=MAX_FIELD_WIDTH_M, description=(
        "0.5 to 90 m (FIFA's widest pitch)"))] = 3.60
    border_side_m: Gap = 0.20
    border_end_m: Gap = 0.30
    goal_width_m: Length = 0.80
    goal_depth_m: Length = 0.30
    penalty_area_width_m: Length = 1.30
    penalty_area_depth_m: Length = 0.65
    centre_circle_diameter_m: Length = 0.36
    throw_in_inset_m: Gap = 0.40
    throw_in_end_margin_m: Gap = 1.00
    ball_radius_m: Annotated[float, Field(gt=0, le=MAX_BALL_RADIUS_M,
                                          description="at most 0.5 m")] = 0.042

    @model_validator(mode="after")
    def _consistent(self) -> FieldConfig:
        # Each rule blames the key of the smaller part (LocatedError), not the whole field.
        if self.goal_width_m >= self.width_m:
            raise LocatedError("goal_width_m must be smaller than width_m", ("goal_width_m",))
        if self.penalty_area_width_m >= self.width_m:
            raise LocatedError("penalty_area_width_m must be smaller than width_m",
                               ("penalty_area_width_m",))
        if self.penalty_area_depth_m >= self.length_m / 2:
            raise LocatedError("penalty_area_depth_m must be smaller than half of length_m",
                               ("penalty_area_depth_m",))
        if 2 * self.throw_in_inset_m >= self.width_m:
            raise LocatedError("throw_in_inset_m must be less than half of width_m",
                               ("throw_in_inset_m",))
        if 2 * self.throw_in_end_margin_m >= self.length_m:
            raise LocatedError("throw_in_end_margin_m must be less than half of length_m",
                               ("throw_in_end_margin_m",))
        if self.goal_depth_m > self.border_end_m + 1e-12 and self.border_end_m > 0:
            # A goal deeper than the carpet behind it would stick out of the world.
            raise LocatedError("goal_depth_m must not exceed border_end_m", ("goal_depth_m",))
        return self

    @property
    def half_length(self) -> float:
        """Half the field length (m)."""
        return self.length_m / 2

    @property
    def half_width(self) -> float:
        """Half the field width (m)."""
        return self.width_m / 2

    @property
    def half_goal(self) -> float:
        """Half the goal width (m)."""
        return self.goal_width_m / 2

class RefereeConfig(Strict):
    """Referee rules; each can be switched off or tuned (``spec/rules.md``)."""

    goals: bool = True
    ball_out: bool = True
    out_shift_m: Gap = 1.0
    step_back_m: Gap = 0.30
    holding: bool = True
    hold_limit_s: Duration = 3.0
    hold_cooldown_s: Wait = 1.0
    illegal_defender: bool = True
    illegal_defender_penalty_s: Wait = 30.0


class RobotConfig(OmitDefaults, Strict):
    """Robot kinematics (AIBO ERS-7, paper sec. 3.3, eqs. 8 and 20)."""

    omit_when_default: ClassVar[tuple[str, ...]] = ("dribble_speed_m_s",)

    speed_m_s: Annotated[float, Field(ge=MIN_SPEED_M_S, le=MAX_SPEED_M_S, description=(
        "walking speed v_R, 0.01 to 10 m/s"))] = 0.40
    turn_rate_deg_s: Annotated[float, Field(ge=MIN_TURN_RATE_DEG_S, le=MAX_TURN_RATE_DEG_S,
                                            description=("turn rate ω_R, 1 to 720 °/s "
                                                         "(4π rad/s)"))] = 120.0
    radius_m: Annotated[float, Field(gt=0, le=MAX_ROBOT_RADIUS_M,
                                     description="at most 2 m")] = 0.12
    dribble_speed_m_s: Annotated[float, Field(ge=MIN_SPEED_M_S, le=MAX_SPEED_M_S, description=(
        "speed walking with the ball, 0.01 m/s to speed_m_s; default speed_m_s"))] | None = None

    @model_validator(mode="after")
    def _dribble_not_faster(self) -> RobotConfig:
        if (self.dribble_speed_m_s or 0.0) > self.speed_m_s:
            raise LocatedError("must not exceed speed_m_s", ("dribble_speed_m_s",))
        return self

    @property
    def dribble_speed(self) -> float:
        """The holder's speed walking with the ball (m/s); ``speed_m_s`` by default."""
        return self.speed_m_s if self.dribble_speed_m_s is None else self.dribble_speed_m_s

    @property
    def turn_rate_rad_s(self) -> float:
        """The turn rate ω_R (rad/s)."""
        return math.radians(self.turn_rate_deg_s)


class ModelParams(Strict):
    """Constants of the GSS model and the decision map (paper's defaults)."""

    nu1_hz: Rate = Field(0.3, description="eq. 13 rate ν1, at most 100 Hz")
    nu2_hz: Rate = Field(0.12, description="eq. 21 dribbling punishment ν2, at most 100 Hz")
    tau_s: Wait = Field(0.3, description="eq. 16 constant τ, at most 3600 s")
    hold_time_s: Duration = Field(3.0, description="maximum ball holding time T_hold, "
                                  "at most 3600 s")
    block_radius_m: Annotated[float, Field(ge=0, le=5.0)] = Field(
        0.15, description="an opponent centre this close to a kick path blocks it (≤ 5 m)"
    )
    avoid_step_deg: Annotated[float, Field(ge=0.5, le=90, description=(
        "step of the obstacle-avoiding axes, 0.5 to 90°"))] = 5.0
    avoid_max_deg: Annotated[float, Field(ge=0, le=180)] = 90.0
    grid_radii: Annotated[int, Field(ge=1, le=MAX_GRID_POINTS, description=(
        "radii of the decision map; radii × headings at most 200,000"))] = 24
    grid_headings: Annotated[int, Field(ge=1, le=MAX_GRID_POINTS, description=(
        "headings of the decision map; radii × headings at most 200,000"))] = 48
    filter: Literal["gaussian", "montecarlo"] = "gaussian"
    mc_samples: Annotated[int, Field(ge=1, le=100_000, description=(
        "Monte Carlo filter samples per point; points × samples at most 2,000,000"))] = 64
    mc_seed: Annotated[int, Field(ge=0, le=MAX_SEED)] = 0

    @model_validator(mode="after")
    def _grid_fits(self) -> ModelParams:
        m = self.grid_radii * self.grid_headings
        if m > MAX_GRID_POINTS:
            raise ValueError(
                f"grid_radii × grid_headings = {m} points is too large "
                f"(at most {MAX_GRID_POINTS} are allowed)"
            )
        if self.filter == "montecarlo" and m * self.mc_samples > MAX_MC_FILTER_SAMPLES:
            raise ValueError(
                f"montecarlo filter would draw {m * self.mc_samples:,} samples "
                f"(grid points × mc_samples must stay ≤ {MAX_MC_FILTER_SAMPLES:,})"
            )
        return self


class Kick(OmitDefaults, Strict):
    """One kick: where the ball stops, in polar coordinates relative to the kicker.

    ``mu_r`` and ``sigma_r`` are metres; angles are degrees from the robot's heading.
    """

    omit_when_default: ClassVar[tuple[str, ...]] = ("n", "duration_s")

    name: Annotated[str, Field(min_length=1, max_length=64)]
    mu_r: Annotated[Length, Field(description="mean kick distance, at most 120 m")]
    mu_theta_deg: Annotated[float, Field(ge=-360, le=360)]
    sigma_r: Annotated[Length, Field(description="spread of the distance, at most 120 m")]
    sigma_theta_deg: Annotated[float, Field(ge=0.1, le=180, description="0.1 to 180°")]
    status: Literal["measured", "illustrative", "fitted"] = "illustrative"
    n: Annotated[int, Field(ge=1, le=10_000_000, strict=True, description=(
        "how many trials the row was fitted from (``gss kicks fit``); optional"))] | None = None
    note: Annotated[str, Field(max_length=2000)] | None = None
    duration_s: Annotated[Wait, Field(description=(
        "how long the kick takes, at most 3600 s; default physics.kick_time_s"))] | None = None

    @property
    def mu_theta(self) -> float:
        """The mean kick angle μ_θ (rad)."""
        return math.radians(self.mu_theta_deg)

    @property
    def sigma_theta(self) -> float:
        """The standard deviation of the kick angle σ_θ (rad)."""
        return math.radians(self.sigma_theta_deg)


class KickTable(Strict):
    """A named table of kicks (``spec/kicks.md``)."""

    name: Annotated[str, Field(min_length=1, max_length=120)]
    source: Annotated[str, Field(max_length=2000)] | None = None
    kicks: Annotated[list[Kick], Field(min_length=1, max_length=64)]

    @field_validator("kicks")
    @classmethod
    def _unique_names(cls, kicks: list[Kick]) -> list[Kick]:
        seen: set[str] = set()
        for k in kicks:
            if k.name in seen:
                raise ValueError(f"duplicate kick name '{k.name}' (names must be unique)")
            seen.add(k.name)
        return kicks

    @property
    def mu_max(self) -> float:
        """Longest mean kick distance μ_max (m)."""
        return max(k.mu_r for k in self.kicks)

    @property
    def mean_sigma_theta(self) -> float:
        """Mean angular spread σ̄_θ over the table (rad), eq. 12."""
        return sum(k.sigma_theta for k in self.kicks) / len(self.kicks)

    def names(self) -> list[str]:
        """Return the kick names in table order."""
        return [k.name for k in self.kicks]


class Budget(Strict):
    """The work a match or tournament may ask for before it starts (``budget:``).

    gsscli estimates, before playing anything, the simulator steps (matches ×
    halves × half_length_s / dt_s) and the peak memory of one process (a strategy's
    largest decision; for a tournament also the parent's results and statistics),
    and refuses work beyond these limits with the estimate and how to raise them
    (``BudgetError``, exit 2). Raise them here or with ``--budget-steps`` /
    ``--budget-memory-mb``. The defaults let ~4,000 full-length matches run (a few
    CPU-hours) in at most 1 GB a process; see docs/simulator.md, "Budget".
    """

    max_steps: Annotated[float, Field(gt=0, le=1e15, description=(
        "simulator steps over all matches (default 1e8: ~4,000 matches of 2 × 600 s at "
        "dt 0.05 s)"))] = float(DEFAULT_MAX_STEPS)
    max_memory_mb: Annotated[float, Field(gt=0, le=1e7, description=(
        "estimated peak memory of one process in MB (default 1024)"))] = DEFAULT_MAX_MEMORY_MB


def default_kick_table() -> KickTable:
    """Return the AIBO ERS-7 table of ``spec/kicks.md`` (= ``kick_tables/aibo_ers7.yaml``)."""
    rows = [
        ("forward", 2.20, 0, 0.78, 14.6, "measured"),
        ("soft-forward", 0.60, 0, 0.15, 8, "illustrative"),
        ("head-left", 1.20, 75, 0.30, 15, "illustrative"),
        ("head-right", 1.20, -75, 0.30, 15, "illustrative"),
        ("side-left", 0.70, 90, 0.15, 12, "illustrative"),
        ("side-right", 0.70, -90, 0.15, 12, "illustrative"),
        ("back", 0.90, 180, 0.30, 20, "illustrative"),
    ]
    return KickTable(
        name="aibo-ers7",
        source="forward: 50 measured ERS-7 trials (UT Austin Villa, 2007); the rest illustrative",
        kicks=[
            Kick(
                name=n, mu_r=r, mu_theta_deg=t, sigma_r=sr, sigma_theta_deg=st,
                status=s,
            )
            for n, r, t, sr, st, s in rows
        ],
    )
