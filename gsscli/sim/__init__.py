"""The built-in 4 vs 4 kinematic simulator with a referee (``spec/rules.md``).

Both teams run the same base behaviour; only the strategy — what the robot holding
the ball does with it — differs, as in the paper's experiment (UChile HL-SIM).

Modules: :mod:`~gsscli.sim.config` (MatchConfig), :mod:`~gsscli.sim.state` (the
world), :mod:`~gsscli.sim.dynamics` (kinematics, ball, contacts),
:mod:`~gsscli.sim.behaviour` (roles, goalkeeper, the holder's plan),
:mod:`~gsscli.sim.referee` (rules), :mod:`~gsscli.sim.match` (the loop,
:func:`play_match`), :mod:`~gsscli.sim.log` (the JSON Lines event log and its
schema), :mod:`~gsscli.sim.result`, :mod:`~gsscli.sim.invariants` (debug checks),
:mod:`~gsscli.sim.bench` (speed).

Notes
-----
Readings of the spec that are this simulator's own choices:

- Robots turn, then walk (omnidirectionally) with the step's remaining time, so
  reaching a point takes exactly eq. 8's time; a holder dribbles at v_R and pivots
  about the ball at ω_R, so an unobstructed action takes eq. 20's t_d.
- A strategy decides once, when its robot takes the ball, in its own frame; the
  holder then executes (Δx, Δθ, kick). The ball cannot be taken from a holder (only
  blocked); the referee takes it after T_hold.
- A robot takes a free ball that is at its front (±``take_angle_deg``), within
  ``take_margin_m`` of contact and slower than ``take_speed_m_s``; a faster ball
  bounces. Ball physics values are illustrative (``PhysicsConfig``).
- "Enters its penalty area" is the robot's centre inside the area; the base
  behaviour keeps field players out, so only a holder's own dribble or pivot, or a
  push, can take one in. Removed robots wait off the carpet; half time restores
  everybody.
- Possession share is the in-play time a team was the last to hold the ball.

Measured (2 × 600 s, the shipped ``configs/match.yaml``, seeds 1–16): 5.5 goals a
match (2–9), 55 balls out, GSS (faithful) beats greedy by 1.75 ± 1.19 goals
(95% interval; 11 wins, 3 draws, 2 losses) with 79% possession; GSS against itself
over 100 short matches shows no side bias. A full match takes about 2.2 s on one
core (≈ 540× real time): ~45% in GSS decisions (~2 ms each, ~400 a match), the rest
~50 µs a step, half of it the base behaviour (eq. 8 times, intercepts, positioning).

The model's pathology in play (kept as the default; remedy ``shoot_margin``):
eq. 13 saturates, so a free ball that the own team reaches with some free time is
worth nearly a goal (≈ 0.93–0.95) anywhere near or in front of the opposite goal,
while a real shot's filtered value is lowered by the part of its spread that ends
beside the posts. GSS therefore pushes the ball to itself or passes back instead of
shooting: of its decisions 1.5–2.0 m from the goal only 14% shoot (71% at 1.0–1.5 m,
all closer); with only the keeper ahead at 1.2 m from the goal it kicks the ball
back to midfield (π̂ 0.81 against 0.59 for the shot). With
``strategy: {name: gss, params: {shoot_margin: 0.4}}`` (shoot when the best shot is
within 0.4 of the best point) GSS beats greedy by 6.0 ± 1.0 goals (16 of 16 wins,
9.2 goals a match).
"""

from __future__ import annotations

from gsscli.sim.config import MatchConfig, StrategySpec, TeamConfig, load_match_config
from gsscli.sim.match import play_match
from gsscli.sim.result import MatchResult

__all__ = [
    "MatchConfig",
    "MatchResult",
    "StrategySpec",
    "TeamConfig",
    "load_match_config",
    "play_match",
]
