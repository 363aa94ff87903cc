"""The situation a decision is about: the ball, both teams' poses, who holds the ball."""

from __future__ import annotations

from dataclasses import dataclass

from gsscli.model.geometry import FloatArray

__all__ = ["Possession"]


@dataclass(frozen=True)
class Possession:
    """The robot ``own[holder]`` holds the ball; everything in the own frame (m, rad).

    Attributes
    ----------
    ball : (2,) b0.
    own : (n, 3) own robots (x, y, θ), index 0 the goalkeeper.
    opponents : (m, 3) opponent robots.
    holder : index into ``own`` of the robot with the ball.
    held_s : how long it has held the ball already (s).
    """

    ball: FloatArray
    own: FloatArray
    opponents: FloatArray
    holder: int
    held_s: float = 0.0
