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
from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from gsscli.configs.located import LocatedError

# Largest decision grid we agree to allocate: each point costs a few hundred bytes
# across the kick/axis arrays, so 200k points stays well under a gigabyte.
MAX_GRID_POINTS = 200_000


class Strict(BaseModel):
    """Base: unknown keys are errors, NaN/inf rejected, models immutable."""

    model_config = ConfigDict(extra="forbid", allow_inf_nan=False, frozen=True)


Pos = Annotated[float, Field(gt=0)]
NonNeg = Annotated[float, Field(ge=0)]


class FieldConfig(Strict):
    """Field geometry (RoboCup 2006 Four-Legged League defaults), metres."""

    length_m: Pos = 5.40
    width_m: Pos = 3.60
    border_side_m: NonNeg = 0.20
    border_end_m: NonNeg = 0.30
    goal_width_m: Pos = 0.80
    goal_depth_m: Pos = 0.30
    penalty_area_width_m: Pos = 1.30
    penalty_area_depth_m: Pos = 0.65
    centre_circle_diameter_m: Pos = 0.36
    throw_in_inset_m: NonNeg = 0.40
    throw_in_end_margin_m: NonNeg = 1.00
    ball_radius_m: Pos = 0.042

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
        return self.length_m / 2

    @property
    def half_width(self) -> float:
        return self.width_m / 2

    @property
    def half_goal(self) -> float:
        return self.goal_width_m / 2

class RefereeConfig(Strict):
    """Referee rules; each can be switched off or tuned (``spec/rules.md``)."""

    goals: bool = True
    ball_out: bool = True
    out_shift_m: NonNeg = 1.0
    step_back_m: NonNeg = 0.30
    holding: bool = True
    hold_limit_s: Pos = 3.0
    hold_cooldown_s: NonNeg = 1.0
    illegal_defender: bool = True
    illegal_defender_penalty_s: NonNeg = 30.0


class RobotConfig(Strict):
    """Robot kinematics (AIBO ERS-7, paper sec. 3.3, eq. 8)."""

    speed_m_s: Pos = 0.40
    turn_rate_deg_s: Pos = 120.0
    radius_m: Pos = 0.12

    @property
    def turn_rate_rad_s(self) -> float:
        return math.radians(self.turn_rate_deg_s)


class ModelParams(Strict):
    """Constants of the GSS model and the decision map (paper's defaults)."""

    nu1_hz: NonNeg = Field(0.3, description="eq. 13 rate ν1")
    nu2_hz: NonNeg = Field(0.12, description="eq. 21 dribbling punishment ν2")
    tau_s: NonNeg = Field(0.3, description="eq. 16 constant τ")
    hold_time_s: Pos = Field(3.0, description="maximum ball holding time T_hold")
    block_radius_m: NonNeg = Field(
        0.15, description="an opponent centre this close to a kick path blocks it"
    )
    avoid_step_deg: Annotated[float, Field(gt=0, le=90)] = 5.0
    avoid_max_deg: Annotated[float, Field(ge=0, le=180)] = 90.0
    grid_radii: Annotated[int, Field(ge=1)] = 24
    grid_headings: Annotated[int, Field(ge=1)] = 48
    filter: Literal["gaussian", "montecarlo"] = "gaussian"
    mc_samples: Annotated[int, Field(ge=1, le=100_000)] = 64
    mc_seed: int = 0

    @model_validator(mode="after")
    def _grid_fits(self) -> ModelParams:
        m = self.grid_radii * self.grid_headings
        if m > MAX_GRID_POINTS:
            raise ValueError(
                f"grid_radii × grid_headings = {m} points is too large "
                f"(at most {MAX_GRID_POINTS} are allowed)"
            )
        if self.filter == "montecarlo" and m * self.mc_samples > 20_000_000:
            raise ValueError(
                f"montecarlo filter would draw {m * self.mc_samples} samples "
                "(grid points × mc_samples must stay ≤ 20,000,000)"
            )
        return self


class Kick(Strict):
    """One kick: where the ball stops, in polar coordinates relative to the kicker.

    ``mu_r`` and ``sigma_r`` are metres; angles are degrees from the robot's heading.
    """

    name: Annotated[str, Field(min_length=1, max_length=64)]
    mu_r: Pos
    mu_theta_deg: Annotated[float, Field(ge=-360, le=360)]
    sigma_r: Pos
    sigma_theta_deg: Annotated[float, Field(gt=0, le=180)]
    status: Literal["measured", "illustrative", "fitted"] = "illustrative"
    note: str | None = None

    @property
    def mu_theta(self) -> float:
        return math.radians(self.mu_theta_deg)

    @property
    def sigma_theta(self) -> float:
        return math.radians(self.sigma_theta_deg)


class KickTable(Strict):
    """A named table of kicks (``spec/kicks.md``)."""

    name: Annotated[str, Field(min_length=1)]
    source: str | None = None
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
        return [k.name for k in self.kicks]


def default_kick_table() -> KickTable:
    """The AIBO ERS-7 table of ``spec/kicks.md`` (= ``kick_tables/aibo_ers7.yaml``)."""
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
