"""One compiled call per simulator step: behaviour, the free ball, contacts, the referee's look.

A step of the match loop (:meth:`gsscli.sim.match._Match.step`) used to be a chain of
Python calls — the compiled behaviour, the compiled contact resolution, then the
referee's rules in Python, looping over the 8 robots every step although the referee
has something to call in about one step in fifty. :func:`step` does all of it in one
compiled call (:mod:`gsscli.sim.jit`) and tells the match loop what is left for Python:

- a robot takes the ball (``>= TAKE``: ``TAKE + robot``): its strategy decides, then
  :func:`settle_due` resolves the contacts and looks for the referee;
- otherwise a bit set of what the referee has to look at (``DUE_*``; 0: nothing, by
  far the most common step), and the match loop runs the Python referee
  (:mod:`gsscli.sim.referee`) only when it is not 0.

The checks are the referee's own compiled conditions (``referee._ball_outside`` …), so
the Python referee called on a step with bits set does exactly what it did when it
ran every step, and does nothing on any other step.
"""

from __future__ import annotations

import numpy as np

from gsscli.sim.behaviour import _step_robots
from gsscli.sim.contest import _contest
from gsscli.sim.dynamics import _settle
from gsscli.sim.jit import borrowed, njit
from gsscli.sim.plan import GRAB, P_PHASE, P_UNTIL, _execute_plan
from gsscli.sim.referee import _ball_outside, _holding_due, _illegal_defenders, _returning
from gsscli.sim.state import (
    BX,
    BY,
    HOLDER,
    K_AREA_MARGIN,
    K_DT,
    LAST_TOUCH,
    N_TEAM,
    R_HOLD_LIMIT,
    R_HOLDING,
    R_ILLEGAL,
    Consts,
    World,
)

__all__ = ["DUE_BALL", "DUE_HOLD", "DUE_ILLEGAL", "DUE_RETURN", "TAKE", "held_steps",
           "quiet_steps", "referee_due", "settle_due", "step"]

DUE_BALL = 1  # the ball is past a line: goal or out
DUE_RETURN = 2  # a removed robot's penalty is over
DUE_HOLD = 4  # the holder has held the ball too long
DUE_ILLEGAL = 8  # a field player stands in its own penalty area
TAKE = 16  # step(): TAKE + robot when ``robot`` takes the ball


@njit(export="i8(f8[:, ::1], b1[::1], f8[::1], i8[::1], f8[::1], f8[::1], f8[::1], f8[::1], "
             "f8, f8)")
def _referee_due(rob: np.ndarray, act: np.ndarray, ball: np.ndarray, ints: np.ndarray,
                 sgn: np.ndarray, k: np.ndarray, ref: np.ndarray, pen: np.ndarray, t: float,
                 hold_start: float) -> int:
    """Return what the referee has to look at now, as ``DUE_*`` bits (0: nothing)."""
    due = 0
    if _ball_outside(ball, k):
        due |= DUE_BALL
    if _returning(act, pen, t):
        due |= DUE_RETURN
    if _holding_due(ints, t, hold_start, ref[R_HOLDING] != 0.0, ref[R_HOLD_LIMIT]):
        due |= DUE_HOLD
    if ref[R_ILLEGAL] != 0.0 and _illegal_defenders(rob, act, sgn, k):
        due |= DUE_ILLEGAL
    return due


@njit(export="i8(f8[:, ::1], b1[::1], f8[::1], i8[::1], f8[::1], f8[::1], f8[:, ::1], "
             "f8[::1], f8[::1], f8, f8)")
def _settle_due(rob: np.ndarray, act: np.ndarray, ball: np.ndarray, ints: np.ndarray,
                sgn: np.ndarray, k: np.ndarray, rr: np.ndarray, ref: np.ndarray,
                pen: np.ndarray, t: float, hold_start: float) -> int:
    """Resolve contacts and the field's limits (``dynamics._settle``), then :func:`_referee_due`."""
    rob, act, ball, ints, sgn, k = (borrowed(rob), borrowed(act), borrowed(ball), borrowed(ints),
                                    borrowed(sgn), borrowed(k))
    rr, ref, pen = borrowed(rr), borrowed(ref), borrowed(pen)
    _settle(rob, act, ball, ints, sgn, k, rr, k[K_AREA_MARGIN])
    return _referee_due(rob, act, ball, ints, sgn, k, ref, pen, t, hold_start)


@njit(export="i8(f8[:, ::1], b1[::1], f8[::1], i8[::1], f8[::1], f8[::1], f8[:, ::1], "
             "f8[:, ::1], f8[::1], f8[::1], f8, f8)")
def _step(rob: np.ndarray, act: np.ndarray, ball: np.ndarray, ints: np.ndarray,
          sgn: np.ndarray, k: np.ndarray, rr: np.ndarray, posts: np.ndarray, ref: np.ndarray,
          pen: np.ndarray, t: float, hold_start: float) -> int:
    """Run both teams' behaviour and the free ball, then contacts and the referee's look.

    Returns ``TAKE + robot`` before the contacts when a robot takes the ball (see
    :func:`step`). Its arrays, and those of the other exported steps, are borrowed
    views (``jit.borrowed``): the helpers they call count no references to them.
    """
    rob, act, ball, ints, sgn, k = (borrowed(rob), borrowed(act), borrowed(ball), borrowed(ints),
                                    borrowed(sgn), borrowed(k))
    rr, posts, ref, pen = borrowed(rr), borrowed(posts), borrowed(ref), borrowed(pen)
    taker = _step_robots(rob, act, ball, ints, sgn, k, rr, posts, t)
    if taker >= 0:
        return TAKE + taker
    return _settle_due(rob, act, ball, ints, sgn, k, rr, ref, pen, t, hold_start)


@njit(export="UniTuple(i8, 2)(f8[:, ::1], b1[::1], f8[::1], i8[::1], f8[::1], f8[::1], "
             "f8[:, ::1], f8[:, ::1], f8[::1], f8[::1], i8, i8, f8, i8, f8[::1])")
def _quiet_steps(rob: np.ndarray, act: np.ndarray, ball: np.ndarray, ints: np.ndarray,
                 sgn: np.ndarray, k: np.ndarray, rr: np.ndarray, posts: np.ndarray,
                 ref: np.ndarray, pen: np.ndarray, k0: int, n_max: int, hold_start: float,
                 watch: int, before: np.ndarray) -> tuple[int, int]:
    """Run :func:`_step` for steps k0, k0 + 1, … (time (k0 + s)·dt) while nothing needs Python.

    Stops after at most ``n_max`` steps, after a step whose ``due`` is not 0, or, with
    ``watch`` ≥ 0, after a step that leaves the last touch of the ball with a robot not
    of team ``watch``. Returns (steps played, the last ``due``); ``before`` is written:
    the ball before the last step.
    """
    rob, act, ball, ints, sgn, k = (borrowed(rob), borrowed(act), borrowed(ball), borrowed(ints),
                                    borrowed(sgn), borrowed(k))
    rr, posts, ref, pen = borrowed(rr), borrowed(posts), borrowed(ref), borrowed(pen)
    before = borrowed(before)
    for s in range(n_max):
        before[0] = ball[BX]
        before[1] = ball[BY]
        due = _step(rob, act, ball, ints, sgn, k, rr, posts, ref, pen, (k0 + s) * k[K_DT],
                    hold_start)
        if due != 0:
            return s + 1, due
        lt = ints[LAST_TOUCH]
        if watch >= 0 and lt >= 0 and lt // N_TEAM != watch:
            return s + 1, 0
    return n_max, 0


def quiet_steps(world: World, consts: Consts, k0: int, n_max: int, watch: int,
                before: np.ndarray) -> tuple[int, int]:
    """Play a free ball while nothing needs Python (``Match.quiet_steps``).

    The world must have no holder (a held ball is :func:`held_steps`'). Returns (steps
    played, ``due`` of the last one), and writes the ball before the last one to ``before``.
    """
    n, due = _quiet_steps(world.rob, world.act, world.ball, world.ints, world.sgn, consts.k,
                          consts.rr, consts.post_xyr, consts.ref, world.pen, k0, n_max,
                          world.hold_start, watch, before)
    return int(n), int(due)


@njit(export="Tuple((i8, i8, b1))(f8[:, ::1], b1[::1], f8[::1], i8[::1], f8[::1], f8[::1], "
             "f8[:, ::1], f8[:, ::1], f8[::1], f8[::1], f8[::1], f8, i8, i8, f8, f8, "
             "f8[::1])")
def _held_steps(rob: np.ndarray, act: np.ndarray, ball: np.ndarray, ints: np.ndarray,
                sgn: np.ndarray, k: np.ndarray, rr: np.ndarray, posts: np.ndarray,
                ref: np.ndarray, pen: np.ndarray, pl: np.ndarray, t0: float, k0: int,
                n_max: int, hold_start: float, steal_time: float, before: np.ndarray
                ) -> tuple[int, int, bool]:
    """Run the holder's plan ``pl`` and :func:`_step` for steps k0, k0 + 1, … (see below).

    The steps' times are the match loop's: t0 (the world's clock), then (k0 + s)·dt.

    Stops before a step whose GRAB is over (the strategy decides: not played here),
    after a step whose plan says kick (played up to the kick: the kick and that step's
    :func:`_step` are the caller's), after a step whose ``due`` is not 0, after a step
    that ends with an opponent taking the ball (with ``steal_time`` ≥ 0, ball contests:
    the touches are timed at the step's end as ``Match.steal`` times them, which then
    finds the same thief), or after ``n_max`` steps. Returns (steps played, the last
    ``due``, kick now); ``before`` is written: the ball before the last step.
    """
    rob, act, ball, ints, sgn, k = (borrowed(rob), borrowed(act), borrowed(ball), borrowed(ints),
                                    borrowed(sgn), borrowed(k))
    rr, posts, ref, pen = borrowed(rr), borrowed(posts), borrowed(ref), borrowed(pen)
    pl, before = borrowed(pl), borrowed(before)
    i, dt = ints[HOLDER], k[K_DT]
    for s in range(n_max):
        t = t0 if s == 0 else (k0 + s) * dt
        if int(pl[P_PHASE]) == GRAB and t >= pl[P_UNTIL] - 1e-9:
            return s, 0, False
        before[0] = ball[BX]
        before[1] = ball[BY]
        if _execute_plan(rob, ball, k, rr, pl, i, t, dt):
            return s + 1, 0, True
        due = _step(rob, act, ball, ints, sgn, k, rr, posts, ref, pen, t, hold_start)
        if steal_time >= 0.0 and _contest(rob, act, ball, ints, k, rr, pl, t + dt,
                                          steal_time) >= 0:
            return s + 1, due, False
        if due != 0:
            return s + 1, due, False
    return n_max, 0, False


def held_steps(world: World, consts: Consts, pl: np.ndarray, k0: int, n_max: int,
               steal_time: float, before: np.ndarray) -> tuple[int, int, bool]:
    """Play the holder's plan while nothing needs Python (``Match.held_steps``).

    ``pl``: the plan's array (:func:`gsscli.sim.plan.plan_array`), updated in place; the
    first step is at the world's time (``k0``·dt in the match loop). Returns (steps
    played, ``due`` of the last one, whether its kick is due); ``n_max`` = 1 is
    ``Match.step``'s one held step. ``steal_time``: ``physics.steal_time_s`` with ball
    contests, else −1.
    """
    n, due, kick = _held_steps(world.rob, world.act, world.ball, world.ints, world.sgn, consts.k,
                               consts.rr, consts.post_xyr, consts.ref, world.pen, pl, world.t,
                               k0, n_max, world.hold_start, steal_time, before)
    return int(n), int(due), bool(kick)


def step(world: World, consts: Consts) -> int:
    """Run one step of everything but the holder's plan and the strategies, in place.

    Both teams' base behaviour (``behaviour._step_robots``), the free ball rolls; if a
    robot can take the ball, return ``TAKE + robot`` at once (contacts not resolved
    yet: the match loop gives it the ball, then calls :func:`settle_due`); else
    resolve the contacts and return the ``DUE_*`` bits of :func:`referee_due`.
    """
    due: int = _step(world.rob, world.act, world.ball, world.ints, world.sgn, consts.k,
                     consts.rr, consts.post_xyr, consts.ref, world.pen, world.t,
                     world.hold_start)
    return due


def settle_due(world: World, consts: Consts) -> int:
    """Resolve the contacts and the field's limits, then return :func:`referee_due`'s bits.

    The margin outside a penalty area is the behaviour's ``area_margin_m`` (``K_AREA_MARGIN``).
    """
    due: int = _settle_due(world.rob, world.act, world.ball, world.ints, world.sgn, consts.k,
                           consts.rr, consts.ref, world.pen, world.t, world.hold_start)
    return due


def referee_due(world: World, consts: Consts) -> int:
    """Return what the referee has to look at now as ``DUE_*`` bits; 0: every rule passes.

    Bits: the ball past a line (:func:`~gsscli.sim.referee.check_ball` may call a goal
    or out), a removed robot due back (``return_robots``), the holder over its limit
    (``check_holding``, when the rule is on), a field player in its own area
    (``check_illegal_defenders``, when the rule is on).
    """
    return int(_referee_due(world.rob, world.act, world.ball, world.ints, world.sgn, consts.k,
                            consts.ref, world.pen, float(world.t), float(world.hold_start)))
