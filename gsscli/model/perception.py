r"""Noisy views of a situation (perception noise, :mod:`gsscli.configs.perception`).

A view with noise replaces the ball b, every robot's position p and heading θ by

.. math:: \tilde b = b + \epsilon_b,\quad \tilde p = p + \epsilon_p,\quad
          \tilde\theta = wrap(\theta + \epsilon_\theta),

:math:`\epsilon_b, \epsilon_p \sim \mathcal N(0, \sigma^2 I_2)`,
:math:`\epsilon_\theta \sim \mathcal N(0, \sigma_\theta^2)`, all independent, drawn
from the generator given in a fixed order (ball, own positions, own headings,
opponents' positions, opponents' headings), so that a seed fixes every draw.
"""

from __future__ import annotations

import dataclasses
import math
from typing import TypeVar

import numpy as np

from gsscli.configs.perception import Perception
from gsscli.model.geometry import FloatArray
from gsscli.model.possession import Possession

__all__ = ["noisy_poses", "noisy_view"]

P = TypeVar("P", bound=Possession)


def _wrap(a: FloatArray) -> FloatArray:
    out: FloatArray = np.angle(np.exp(1j * a))
    return out


def noisy_poses(rng: np.random.Generator, perception: Perception, ball: FloatArray,
                own: FloatArray, opponents: FloatArray, samples: int
                ) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Draw ``samples`` noisy copies: balls (N, 2), own (N, n, 3), opponents (N, m, 3)."""
    sb, sp = perception.ball_sigma_m, perception.position_sigma_m
    sh = math.radians(perception.heading_sigma_deg)
    balls = ball[None, :] + rng.normal(0.0, 1.0, (samples, 2)) * sb
    out = []
    for poses in (own, opponents):
        xy = poses[None, :, :2] + rng.normal(0.0, 1.0, (samples, len(poses), 2)) * sp
        th = _wrap(poses[None, :, 2] + rng.normal(0.0, 1.0, (samples, len(poses))) * sh)
        out.append(np.concatenate([xy, th[..., None]], axis=2))
    return balls, out[0], out[1]


def noisy_view(view: P, perception: Perception | None, rng: np.random.Generator) -> P:
    """``view`` as a robot with this perception sees it (the same type, other fields kept).

    Exact perception (None, or every σ 0) returns ``view`` itself and draws nothing
    from ``rng``, so that a match without noise is bit-identical to one before noise
    existed.
    """
    if perception is None or not perception.active:
        return view
    b, o, q = noisy_poses(rng, perception, view.ball, view.own, view.opponents, 1)
    return dataclasses.replace(view, ball=b[0], own=o[0], opponents=q[0])
