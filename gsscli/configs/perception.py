"""Perception noise: how far off a robot's view of the world is.

The ``perception:`` block of a team and the ``uncertainty:`` block of a situation.

A real robot never knows exactly where it, its team mates, the opponents and the
ball are (the paper leaves perception uncertainty as future work). The model here is
the simplest one: independent Gaussian errors, drawn afresh for every view —
the ball's position with σ = ``ball_sigma_m`` on each axis, every robot's position
with ``position_sigma_m`` and its heading with ``heading_sigma_deg``. All zero (the
default) is exact perception.

``perception:`` on a match or tournament team makes that team's strategy decide on
noisy views (:mod:`gsscli.model.perception`); ``uncertainty:`` in a situation file
turns ``gss score`` / ``gss decide`` into expectations over ``samples`` such views.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from gsscli.configs.models import MAX_SEED, Strict

__all__ = ["MAX_NOISE_M", "MAX_SAMPLES", "Perception", "Uncertainty"]

#: A σ beyond the field's half width says nothing about where anything is.
MAX_NOISE_M = 5.0
#: Samples of ``uncertainty:``; ``gss decide`` evaluates one decision map each.
MAX_SAMPLES = 10_000


class Perception(Strict):
    """Gaussian perception errors (σ per axis, m; heading σ, degrees); 0 is exact."""

    ball_sigma_m: Annotated[float, Field(ge=0, le=MAX_NOISE_M, description=(
        "σ of the ball's perceived x and y, 0 to 5 m"))] = 0.0
    position_sigma_m: Annotated[float, Field(ge=0, le=MAX_NOISE_M, description=(
        "σ of every robot's perceived x and y, 0 to 5 m"))] = 0.0
    heading_sigma_deg: Annotated[float, Field(ge=0, le=180, description=(
        "σ of every robot's perceived heading, 0 to 180°"))] = 0.0

    @property
    def active(self) -> bool:
        """Whether any σ is positive (all zero: exact, no random numbers drawn)."""
        return self.ball_sigma_m > 0 or self.position_sigma_m > 0 or self.heading_sigma_deg > 0

    def sigmas(self) -> dict[str, float]:
        """Return the three σ's by their config names (m, m, degrees)."""
        return {"ball_sigma_m": self.ball_sigma_m, "position_sigma_m": self.position_sigma_m,
                "heading_sigma_deg": self.heading_sigma_deg}


class Uncertainty(Perception):
    """A situation's uncertainty.

    The σ's of :class:`Perception`, and ``samples`` views drawn from a generator
    seeded with ``seed``.
    """

    samples: Annotated[int, Field(ge=1, le=MAX_SAMPLES, strict=True, description=(
        "noisy views to average over, 1 to 10,000 (gss decide: one map each)"))] = 100
    seed: Annotated[int, Field(ge=0, le=MAX_SEED, strict=True)] = 0
