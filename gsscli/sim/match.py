"""The match loop: fixed time step, both teams' base behaviour, strategies, referee.

:func:`play_match` is pure (no printing, no files unless a log is asked for) and
deterministic: every random draw — kick outcomes and anything a strategy samples —
comes from one ``np.random.Generator``, so the same config and seed give the same
log, bit for bit. A tournament passes its own generator (from ``SeedSequence``).

One step (dt): the holder executes its ball control action (dribble at v_R, pivot
at ω_R, kick); every other robot runs the base behaviour; contacts are resolved;
the free ball rolls; a robot may take it (its team's strategy then decides the
action once, in the team's own frame); the referee looks at the ball's move and
the robots. A strategy decision costs milliseconds but happens only on a take.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Iterator
from contextlib import redirect_stdout
from pathlib import Path
from typing import Any

import numpy as np

from gsscli.errors import StopFromOutside
from gsscli.model.perception import noisy_view
from gsscli.model.rules import GOAL_FOR, ball_path
from gsscli.sim import behaviour as bh
from gsscli.sim import referee as rf
from gsscli.sim import stepper
from gsscli.sim.config import MatchConfig
from gsscli.sim.contest import update_contest
from gsscli.sim.dynamics import launch, settle
from gsscli.sim.guard import bad_action, build_strategies, crash
from gsscli.sim.invariants import check_world
from gsscli.sim.kickmodel import kick_stop
from gsscli.sim.log import EventSink, JsonlWriter
from gsscli.sim.matchlog import MatchLogging
from gsscli.sim.plan import plan_array, plan_update
from gsscli.sim.result import MatchResult, TeamTally
from gsscli.sim.state import (
    Consts,
    Phase,
    Plan,
    World,
    is_keeper,
    make_consts,
    new_world,
    team_of,
    view_for,
)
from gsscli.sim.stretches import Stretches
from gsscli.strategies.base import NO_KICK, Action, Strategy

__all__ = ["Match", "MatchResult", "play_match"]


def _r(v: float) -> float:
    return round(v, 3)


_GRAB = Action(displacement=(0.0, 0.0), rotation=0.0, kick=NO_KICK)  # the plan of a grab


class _Match(MatchLogging, Stretches):
    """One match in progress (internal; use :func:`play_match`)."""

    def __init__(self, cfg: MatchConfig, rng: np.random.Generator, sink: EventSink | None,
                 record: bool, debug: bool, swap_ends: bool) -> None:
        self.cfg, self.rng, self.sink, self.record, self.debug = cfg, rng, sink, record, debug
        self.swap_ends = swap_ends
        self.c: Consts = make_consts(cfg)
        self.w: World = new_world()
        self.kicks = [t.kicks for t in cfg.teams]
        self.perception = [t.perception for t in cfg.teams]
        self.seed: int | None = None
        self.strategies: list[Strategy] = build_strategies(cfg)
        self.tally = [TeamTally(), TeamTally()]
        self.contest = cfg.physics.contest  # read every step
        if self.contest:  # steals are counted (and reported) only then
            self.tally[0].steals = self.tally[1].steals = 0
        self.names = (cfg.teams[0].name, cfg.teams[1].name)
        self.events = 0
        self.pos_team = -1  # team that held the ball last (possession)
        self.last_kick = -1  # robot whose kick is rolling, for passes
        self.kick_touched = False  # an opponent touched the ball since that kick
        self.half_scores: list[tuple[int, int]] = []
        fi = cfg.log.frame_interval_s
        self.frame_every = max(1, round(fi / cfg.dt_s)) if fi > 0 else 0
        self._before = np.zeros(2)  # the ball before the last step of a stretch

    # ---- ball control --------------------------------------------------------
    def take(self, i: int) -> None:
        w, c = self.w, self.c
        team = team_of(i)
        d = c.robot_r[i] + c.ball_r
        w.x[i] = w.bx - d * math.cos(w.th[i])  # the ball stays; the robot settles behind it
        w.y[i] = w.by - d * math.sin(w.th[i])
        w.holder, w.hold_start, w.last_touch = i, w.t, i
        w.bvx = w.bvy = 0.0
        w.immune = -1
        self.pos_team = team
        tally = self.tally[team]
        tally.takes += 1
        extra: dict[str, Any] = {}
        lk = self.last_kick
        if lk >= 0 and not self.kick_touched and team_of(lk) == team:
            if lk == i:
                tally.self_passes += 1
                extra["self_pass"] = True
            else:
                tally.passes_received += 1
                extra["pass_from"] = lk
        self.last_kick = -1
        self.event("take", team, robot=i, **extra)
        grab = self.cfg.physics.grab_time_s
        if grab > 0.0:  # holds still (the holding clock runs); decides at the end
            w.plan = Plan(i, w.bx, w.by, w.th[i], -1, _GRAB, phase=Phase.GRAB, until=w.t + grab)
            w.vx[i] = w.vy[i] = 0.0
        else:
            self.decide(i)

    def decide(self, i: int) -> None:
        w, team = self.w, team_of(i)
        if is_keeper(i) and self.cfg.behaviour.keeper_ball == "clear":
            action = bh.clearance(w, self.c, i, self.kicks[team])
        else:
            view, _ = view_for(w, team)
            view = noisy_view(view, self.perception[team], self.rng)  # exact: the same view
            when = f"during decide at t={w.t:.2f} s" + (
                "" if self.seed is None else f" of the match with seed {self.seed}")
            try:  # strategy code (see __init__)
                with redirect_stdout(sys.stderr):  # a plug-in's print never reaches stdout
                    action = self.strategies[team].decide(view, self.rng, record=self.record)
            except StopFromOutside:
                raise
            except BaseException as exc:
                raise crash(self.cfg, team, when, exc) from exc
            bad = bad_action(action, self.kicks[team].names())
            if bad is not None:
                raise crash(self.cfg, team, when, bad)
        self.tally[team].decisions += 1
        w.plan = bh.make_plan(w, i, action, self.kicks[team], self.cfg.physics.kick_time_s)
        if w.plan.kick < 0:
            self.tally[team].no_kick_decisions += 1

    def kick(self) -> None:
        w, c = self.w, self.c
        plan = w.plan
        assert plan is not None
        i, team = plan.robot, team_of(plan.robot)
        k = self.kicks[team].kicks[plan.kick]
        r, ang, ex, ey = kick_stop(self.rng, k, w.bx, w.by, w.th[i])
        s = w.sign[team]
        path = ball_path(c.geo, np.array([s * w.bx, s * w.by]), np.array([[s * ex, s * ey]]))
        on_target = bool(path.code[0] == GOAL_FOR)
        tally = self.tally[team]
        tally.kicks += 1
        tally.kicks_by_type[k.name] = tally.kicks_by_type.get(k.name, 0) + 1
        tally.shots_on_goal += on_target
        tgt = plan.action.target
        extra: dict[str, Any] = {}
        if self.record and plan.action.info is not None:
            extra["decision"] = plan.action.info
        if self.sink is None:  # no log: the event is counted, its numbers need no rounding
            self.events += 1
        else:
            self.event("kick", team, robot=i, kick=k.name,
                       target=None if tgt is None else [_r(s * tgt[0]), _r(s * tgt[1])],
                       r=_r(r), angle=_r(ang), end=[_r(ex), _r(ey)], on_target=on_target,
                       **extra)
        launch(w, c, i, r, ang)
        self.last_kick, self.kick_touched = i, False

    def steal(self) -> None:
        """``physics.contest``: an opponent that touched the held ball long enough takes it."""
        w, ph = self.w, self.cfg.physics
        got = update_contest(w, self.c, w.t + self.c.dt, ph.steal_time_s)
        if got is None:
            return
        j, touched = got
        loser = w.holder
        w.no_take_until[loser] = w.t + self.cfg.referee.hold_cooldown_s  # no instant retake
        tally = self.tally[team_of(j)]
        tally.steals = (tally.steals or 0) + 1
        self.event("steal", team_of(j), robot=j, robot_from=loser, touched_s=_r(touched))
        self.take(j)
        self.settle()

    # ---- referee -------------------------------------------------------------
    def kickoff(self, team: int, reason: str) -> None:
        rf.kickoff(self.w, self.c, team)
        self.pos_team, self.last_kick = -1, -1
        self.event("kickoff", team, reason=reason)

    def referee(self, x0: float, y0: float) -> None:
        """Apply the rules: the step's ball move (x0, y0) → now, then the robots."""
        w, c, ref = self.w, self.c, self.cfg.referee
        call = rf.check_ball(w, c, ref, x0, y0)
        if call is not None and call.kind == "goal":
            scorer = call.team
            w.score[scorer] += 1
            self.tally[scorer].goals += 1
            own = w.last_touch >= 0 and team_of(w.last_touch) != scorer
            if own:
                self.tally[1 - scorer].own_goals_conceded += 1
            self.event("goal", scorer, robot=call.robot, own_goal=own,
                       crossing=[_r(v) for v in call.data["crossing"]], score=list(w.score))
            self.kickoff(1 - scorer, "goal")
            return
        placed = call is not None
        if call is not None:  # out
            self.tally[call.team].balls_out += 1
            self.pos_team, self.last_kick = -1, -1
            self.event("out", call.team, robot=call.robot, line=call.data["line"],
                       crossing=[_r(v) for v in call.data["crossing"]],
                       replaced=[_r(v) for v in call.data["replaced"]])
        for back in rf.return_robots(w, c):
            self.event("return", back.team, robot=back.robot)
            placed = True
        if placed:
            self.settle()  # stepped-back and returning robots must not overlap anyone
        hold = rf.check_holding(w, ref)
        if hold is not None:
            self.tally[hold.team].holding_calls += 1
            self.event("hold", hold.team, robot=hold.robot, held_s=_r(hold.data["held_s"]))
        for pen in rf.check_illegal_defenders(w, c, ref):
            self.tally[pen.team].illegal_defender_calls += 1
            self.event("penalty", pen.team, robot=pen.robot, reason="illegal_defender",
                       until=_r(pen.data["until"]))

    # ---- the step ------------------------------------------------------------
    def step(self) -> None:
        w, c = self.w, self.c
        x0, y0 = w.bx, w.by
        if w.holder >= 0 and w.plan is not None and w.plan.phase is Phase.GRAB \
                and w.t >= w.plan.until - 1e-9:
            self.decide(w.holder)  # the grab is over (physics.grab_time_s)
        # One compiled call: the holder's plan (sim/plan.py), both teams' behaviour, the
        # free ball, who may take it; if nobody does, contacts and what the referee has
        # to look at (stepper.DUE_*). A plan that kicks stops it before the behaviour.
        plan = w.plan if w.holder >= 0 else None
        if plan is None:
            due = stepper.step(w, c)
        else:
            pl = plan_array(plan)
            n, due, kick = stepper.held_steps(w, c, pl, 0, 1, -1.0, self._before)
            plan_update(plan, pl)
            assert n == 1, "a grab that is over was decided above"
            if kick:
                self.kick()
                due = stepper.step(w, c)
        self.after_step(due, x0, y0)

    def after_step(self, due: int, x0: float, y0: float) -> None:
        """Finish a step after its compiled call returned ``due``; (x0, y0): the ball before it."""
        w, c = self.w, self.c
        lk = self.last_kick
        if lk >= 0 and not self.kick_touched and w.holder < 0:
            lt = w.last_touch
            if lt >= 0 and team_of(lt) != team_of(lk):
                self.kick_touched = True
        if due >= stepper.TAKE:
            self.take(due - stepper.TAKE)
            due = stepper.settle_due(w, c)
        if self.contest and w.holder >= 0:
            self.steal()
        if due or self.contest:
            self.referee(x0, y0)  # in Python only when a rule may have something to call
        if self.pos_team >= 0:
            self.tally[self.pos_team].possession_s += c.dt

    def settle(self) -> None:
        """Resolve contacts and the field's limits, alternately until nothing moves.

        A robot held by a limit — the carpet, its own penalty area — pushes its
        neighbour; the held ball follows its holder.
        """
        settle(self.w, self.c, self.cfg.behaviour.area_margin_m)

    def run(self, seed: int | None) -> MatchResult:
        for _ in self.steps(seed, every_step=False):
            pass
        return self.result()

    def steps(self, seed: int | None, every_step: bool = True) -> Iterator[None]:
        """Play the match, yielding after every step (:class:`gsscli.env` steps it).

        With ``every_step`` False, stretches of a free ball or of the holder's plan
        are played in one compiled call each (:class:`~gsscli.sim.stretches.Stretches`;
        a stretch ends where a frame is due) and the generator yields after each
        stretch (with invariants checked: step by step).
        """
        cfg, w = self.cfg, self.w
        quiet = not (every_step or self.debug)
        fe = self.frame_every if self.sink is not None else 0  # a stretch ends at a frame
        self.seed = seed
        self.header()
        steps_half = round(cfg.half_length_s / cfg.dt_s)
        first_sign = -1.0 if self.swap_ends else 1.0
        k = 0
        for half in range(cfg.halves):
            flip = cfg.swap_at_half and half % 2 == 1
            w.sign = [-first_sign, first_sign] if flip else [first_sign, -first_sign]
            w.half = half
            rf.restore_all(w)
            before = tuple(w.score)
            w.t = k * cfg.dt_s
            self.event("half", None, half=half, attacks_plus=self.names[0 if w.sign[0] > 0 else 1])
            self.kickoff(half % 2, "half")
            done = 0
            while done < steps_half:
                n = 0
                if quiet:
                    n_max = min(steps_half - done, fe - k % fe if fe else steps_half)
                    n = (self.quiet_steps(k, n_max) if w.holder < 0 else
                         self.held_steps(k, n_max) if w.plan is not None else 0)
                if n == 0:
                    n = 1
                    self.step()
                done += n
                k += n
                w.t = k * cfg.dt_s
                if self.frame_every and k % self.frame_every == 0:
                    self.frame()
                if self.debug:
                    check_world(w, self.c, cfg)
                yield
            self.half_scores.append((w.score[0] - before[0], w.score[1] - before[1]))
        self.event("end", None, score=list(w.score))

    def result(self) -> MatchResult:
        """Return the result of the match played by :meth:`steps`."""
        cfg, w = self.cfg, self.w
        steps_half = round(cfg.half_length_s / cfg.dt_s)
        total = self.tally[0].possession_s + self.tally[1].possession_s
        return MatchResult(
            teams=self.names,
            strategies=(cfg.teams[0].strategy.name, cfg.teams[1].strategy.name),
            score=(w.score[0], w.score[1]),
            half_scores=tuple(self.half_scores),
            duration_s=round(steps_half * cfg.halves * cfg.dt_s, 6),
            stats={self.names[j]: self.tally[j].as_dict(total) for j in (0, 1)},
            seed=self.seed,
            events_count=self.events,
            swap_ends=self.swap_ends,
        )


Match = _Match  #: to step through (``steps(seed)``, ``result()``), for :mod:`gsscli.env`


def play_match(
    config: MatchConfig,
    seed: int | np.random.Generator | None = None,
    *,
    rng: np.random.Generator | None = None,
    log: EventSink | str | Path | None = None,
    record_decisions: bool = False,
    debug: bool = False,
    swap_ends: bool | None = None,
) -> MatchResult:
    """Play one match and return its result.

    Parameters
    ----------
    config : the match.
    seed : an int seed (default ``config.seed``) or a Generator.
    rng : a Generator to use instead (a tournament's, from ``SeedSequence``); the
        result's ``seed`` is then None.
    log : an :class:`~gsscli.sim.log.EventSink` (e.g. ``MemoryLog``) or a path for a
        JSON Lines file (schema in :mod:`gsscli.sim.log`); None logs nothing.
    record_decisions : put the strategy's decision info (``Action.info``; the GSS
        strategy's compact decision map) into kick events.
    debug : check the world's invariants after every step
        (:func:`gsscli.sim.invariants.check_world`; raises ``InvariantError``).
    swap_ends : team A attacks −x in the first half (default ``config.swap_ends``).
    """
    used_seed: int | None = None
    if isinstance(seed, np.random.Generator):
        rng = rng if rng is not None else seed
    elif rng is None:
        used_seed = config.seed if seed is None else int(seed)
        rng = np.random.default_rng(used_seed)
    swap = config.swap_ends if swap_ends is None else swap_ends
    writer = JsonlWriter(log) if isinstance(log, str | Path) else None
    sink = writer if writer is not None else log
    try:
        match = _Match(config, rng, sink, record_decisions, debug, swap)  # type: ignore[arg-type]
        return match.run(used_seed)
    finally:
        if writer is not None:
            writer.close()
