"""The ball holder's plan, executed step by step: dribble, pivot, kick (compiled).

Dribbling moves robot and ball together at the dribbling speed (omnidirectional
walk), the turn pivots the robot about the ball at ω_R, so an unobstructed plan
takes exactly the dribbling time t_d of eq. 20. GRAB and KICKING hold still; a kick
with a kick time goes through KICKING first (:class:`gsscli.sim.state.Phase`).

The plan itself (:class:`gsscli.sim.state.Plan`) stays a Python object, made by
:func:`gsscli.sim.behaviour.make_plan` from what the strategy decided; its numbers
go to the compiled code as one small float array (:func:`plan_array`, entries
``P_*``, the phase as its code ``DRIBBLE`` … ``KICKING``, then the opponents' touches
of the held ball, :mod:`gsscli.sim.contest`) and the phase, its end and the touches
come back (:func:`plan_update`). :func:`_execute_plan` runs in
:func:`gsscli.sim.stepper.held_steps`, for one step (``Match.step``) or many in a row
(``Match.held_steps``).
"""

from __future__ import annotations

import math

import numpy as np

from gsscli.sim.dynamics import _wrap
from gsscli.sim.jit import hypot, njit
from gsscli.sim.state import (
    BX,
    BY,
    DRIBBLE_V,
    K_BALL_R,
    K_DT,
    N_ROBOTS,
    OMEGA,
    RADIUS,
    TH,
    VX,
    VY,
    Phase,
    Plan,
    X,
    Y,
)

__all__ = ["DRIBBLE", "GRAB", "HOLD", "KICK", "KICKING", "PIVOT", "P_PHASE", "P_TOUCH",
           "P_UNTIL", "plan_array", "plan_update"]

# Entries of a plan's array (plan_array): P_TOUCH + j is since when robot j touches the
# held ball (NaN: it does not), for the N_ROBOTS robots.
P_PHASE, P_SPOT_X, P_SPOT_Y, P_HEADING, P_KICK_S, P_UNTIL, P_TOUCH = range(7)
#: The phases in the order of their codes (``PHASES[DRIBBLE] is Phase.DRIBBLE``).
PHASES = (Phase.DRIBBLE, Phase.PIVOT, Phase.KICK, Phase.HOLD, Phase.GRAB, Phase.KICKING)
DRIBBLE, PIVOT, KICK, HOLD, GRAB, KICKING = range(6)
_CODE = {p: float(i) for i, p in enumerate(PHASES)}


_NO_TOUCH = [math.nan] * N_ROBOTS


def plan_array(p: Plan) -> np.ndarray:
    """Return the numbers of plan ``p`` as the compiled code reads them (``P_*`` entries)."""
    touch = _NO_TOUCH
    if p.touch:
        touch = _NO_TOUCH.copy()
        for j, since in p.touch.items():
            touch[j] = since
    return np.array([_CODE[p.phase], p.spot_x, p.spot_y, p.heading, p.kick_s, p.until, *touch])


def plan_update(p: Plan, pl: np.ndarray) -> None:
    """Write back what the compiled code changes: phase, end of GRAB/KICKING, touches."""
    p.phase = PHASES[int(pl[P_PHASE])]
    p.until = float(pl[P_UNTIL])
    touch = pl[P_TOUCH:].tolist()
    p.touch = {j: since for j, since in enumerate(touch) if since == since}  # not NaN


@njit(export="b1(f8[:, ::1], f8[::1], f8[::1], f8[:, ::1], f8[::1], i8, f8, f8)")
def _execute_plan(rob: np.ndarray, ball: np.ndarray, k: np.ndarray, rr: np.ndarray,
                  pl: np.ndarray, i: int, t: float, budget: float) -> bool:
    """Advance robot ``i``'s plan ``pl`` by ``budget`` seconds at time ``t``; True: kick now."""
    phase = int(pl[P_PHASE])
    if phase == GRAB or phase == KICKING:
        rob[VX, i] = 0.0
        rob[VY, i] = 0.0
        return phase == KICKING and t >= pl[P_UNTIL] - 1e-9
    x0, y0 = rob[X, i], rob[Y, i]
    if phase == DRIBBLE:
        dx, dy = pl[P_SPOT_X] - ball[BX], pl[P_SPOT_Y] - ball[BY]
        d = hypot(dx, dy)
        speed = rr[DRIBBLE_V, i]
        reach = speed * budget
        step = reach if reach < d else d  # min(d, reach), as Python's min
        if d > 1e-12:
            rob[X, i] += dx / d * step
            rob[Y, i] += dy / d * step
            ball[BX] += dx / d * step
            ball[BY] += dy / d * step
        if step >= d - 1e-9:
            phase = PIVOT
            budget -= step / speed
        else:
            budget = 0.0
    if phase == PIVOT and budget > 0.0:
        err = _wrap(pl[P_HEADING] - rob[TH, i])
        most = rr[OMEGA, i] * budget
        turn = most if most < abs(err) else abs(err)
        th = _wrap(rob[TH, i] + math.copysign(turn, err))
        reach = rr[RADIUS, i] + k[K_BALL_R]
        rob[TH, i] = th
        rob[X, i] = ball[BX] - reach * math.cos(th)
        rob[Y, i] = ball[BY] - reach * math.sin(th)
        if turn >= abs(err) - 1e-9:
            phase = KICK
    rob[VX, i] = (rob[X, i] - x0) / k[K_DT]
    rob[VY, i] = (rob[Y, i] - y0) / k[K_DT]
    pl[P_PHASE] = phase
    if phase == KICK and pl[P_KICK_S] > 0.0:
        pl[P_PHASE] = KICKING
        pl[P_UNTIL] = t + pl[P_KICK_S]  # the ball leaves at `until`
        return False
    return phase == KICK
