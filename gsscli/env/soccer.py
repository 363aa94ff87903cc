"""``gsscli/Soccer4v4-v0``: the agent decides for one team's ball holder.

The simulator plays a 4 vs 4 match (:mod:`gsscli.sim`) exactly as ``gss match`` does;
whenever a robot of the agent's team takes the ball and its strategy would be asked
(:meth:`gsscli.strategies.Strategy.decide`), the environment stops and the agent
chooses the ball control action instead. The other team runs a named strategy.

Observation (``Box`` of 40 float32, the agent's own frame, attacking +x; m, rad, s):

====== ===================================================================
0–11   own robots (x, y, θ) × 4, robot k at rows 3k..3k+2 (0 the goalkeeper)
12–15  own robots on the field (1) or sent off (0; their pose is then 0)
16–27  opponents (x, y, θ) × 4
28–31  opponents on the field (1) or sent off (0)
32–33  ball (x, y)
34–37  the holder, one-hot over the own robots
38     how long the holder has held the ball (s)
39     the match clock (s)
====== ===================================================================

Action (``Dict``): ``displacement`` Box(2) (Δx, Δy) from the ball to the spot the
holder kicks from (m, own frame, each within ±v_R·T_hold), ``rotation`` Box(1) Δθ
relative to the holder's heading (rad, ±π), ``kick`` Discrete(n): index into the
team's kick table (``env.unwrapped.kick_names``) — exactly a
:class:`~gsscli.strategies.Action`.

Reward: goals for − goals against since the previous decision. An episode is one
match (``half_length_s`` × ``halves``, default 2 × 120 s); it terminates when the match
ends. ``reset(seed=...)`` seeds the match, so the same seed and actions give the same
episode.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from gsscli.sim.config import MatchConfig, load_match_config
from gsscli.sim.match import Match
from gsscli.sim.state import N_TEAM, Plan, wrap
from gsscli.strategies.base import NO_KICK, Action, Strategy, WorldView

__all__ = ["OBS_SIZE", "Soccer4v4Env"]

OBS_SIZE = 40


class _AgentSlot(Strategy):
    """Stands in for the agent's strategy.

    Remembers the view and holds; the environment then replaces the hold by the agent's action.
    """

    name = "agent"
    description = "The Gymnasium agent's decisions (gsscli.env)"

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.pending: WorldView | None = None

    def decide(self, view: WorldView, rng: np.random.Generator, *,
               record: bool = False) -> Action:
        self.pending = view
        return Action(displacement=(0.0, 0.0), rotation=0.0, kick=NO_KICK)


class Soccer4v4Env(gym.Env[np.ndarray, dict[str, Any]]):
    """Decide for one team's ball holder against a named strategy (module doc).

    Parameters
    ----------
    opponent : the other team's strategy (a name of ``gss strategies`` or a plug-in
        reference); default ``greedy``, or the config's.
    config : a match config (path or :class:`~gsscli.sim.MatchConfig`) for the field,
        rules, teams' kicks and robots; the agent team's strategy in it is not used.
    team : which of the config's teams the agent plays (0 = A, 1 = B).
    half_length_s, halves : the match length when no config is given.
    """

    metadata: dict[str, Any] = {"render_modes": []}  # noqa: RUF012 (gymnasium's API)

    def __init__(self, opponent: str | None = None, config: str | Path | MatchConfig | None
                 = None, team: int = 0, half_length_s: float = 120.0, halves: int = 2) -> None:
        if team not in (0, 1):
            raise ValueError("team must be 0 (A) or 1 (B)")
        if config is None:
            cfg = MatchConfig(teams=[{"name": "Agent", "strategy": "greedy"},
                                     {"name": "Opponent", "strategy": opponent or "greedy"}]
                              if team == 0 else
                              [{"name": "Opponent", "strategy": opponent or "greedy"},
                               {"name": "Agent", "strategy": "greedy"}],
                              half_length_s=half_length_s, halves=halves)
        else:
            cfg = config if isinstance(config, MatchConfig) else load_match_config(config)
            if opponent is not None:
                teams = [t.model_dump() for t in cfg.teams]
                teams[1 - team]["strategy"] = opponent
                cfg = MatchConfig.model_validate({**cfg.model_dump(), "teams": teams})
        self.config, self.team = cfg, team
        kicks = cfg.teams[team].kicks
        self.kick_names: list[str] = kicks.names()
        robot = cfg.teams[team].robot
        reach = float(robot.speed_m_s * cfg.referee.hold_limit_s)
        self.action_space = spaces.Dict({
            "displacement": spaces.Box(-reach, reach, shape=(2,), dtype=np.float32),
            "rotation": spaces.Box(-math.pi, math.pi, shape=(1,), dtype=np.float32),
            "kick": spaces.Discrete(len(self.kick_names)),
        })
        f = cfg.field
        hx, hy = f.half_length + f.border_end_m, f.half_width + f.border_side_m
        total = cfg.half_length_s * cfg.halves
        pose_lo, pose_hi = [-hx, -hy, -math.pi], [hx, hy, math.pi]
        low = np.array(pose_lo * N_TEAM + [0.0] * N_TEAM + pose_lo * N_TEAM + [0.0] * N_TEAM
                       + [-hx, -hy] + [0.0] * N_TEAM + [0.0, 0.0], dtype=np.float32)
        high = np.array(pose_hi * N_TEAM + [1.0] * N_TEAM + pose_hi * N_TEAM + [1.0] * N_TEAM
                        + [hx, hy] + [1.0] * N_TEAM + [total, total], dtype=np.float32)
        self._low, self._high = low, high
        self.observation_space = spaces.Box(low, high, dtype=np.float32)
        self._match: Any = None
        self._steps: Any = None
        self._slot: _AgentSlot | None = None
        self._last: np.ndarray | None = None
        self._done = True

    # ---- observation -------------------------------------------------------------------
    def _obs(self, view: WorldView | None) -> np.ndarray:
        obs = np.zeros(OBS_SIZE, dtype=np.float32)
        if view is None:
            return obs
        own_on = (np.ones(N_TEAM, bool) if view.own_active is None
                  else np.asarray(view.own_active, bool))
        opp_on = (np.ones(N_TEAM, bool) if view.opponents_active is None
                  else np.asarray(view.opponents_active, bool))
        obs[0:12] = (view.own * own_on[:, None]).ravel()
        obs[12:16] = own_on
        obs[16:28] = (view.opponents * opp_on[:, None]).ravel()
        obs[28:32] = opp_on
        obs[32:34] = view.ball
        if 0 <= view.holder < N_TEAM:
            obs[34 + view.holder] = 1.0
        obs[38], obs[39] = view.held_s, view.time_s
        return np.clip(obs, self._low, self._high).astype(np.float32)

    def _view_now(self) -> WorldView:
        from gsscli.sim.state import view_for

        view, _ = view_for(self._match.w, self.team)
        return view

    def _info(self) -> dict[str, Any]:
        w = self._match.w
        return {"score": [w.score[self.team], w.score[1 - self.team]], "time_s": float(w.t),
                "kick_names": list(self.kick_names)}

    # ---- running the match ------------------------------------------------------------
    def _advance(self) -> float:
        """Step the match until the agent must decide or the match ends; the reward."""
        assert self._slot is not None
        w = self._match.w
        before = w.score[self.team] - w.score[1 - self.team]
        self._slot.pending = None
        while True:
            try:
                next(self._steps)
            except StopIteration:
                self._done = True
                break
            if self._slot.pending is not None and w.holder >= 0 \
                    and w.holder // N_TEAM == self.team:
                break
            self._slot.pending = None  # the holder lost the ball in the same step
        return float(w.score[self.team] - w.score[1 - self.team] - before)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[np.ndarray, dict[str, Any]]:
        """Start a new match (seeded: the same seed gives the same match); observe."""
        super().reset(seed=seed)
        match_seed = int(self.np_random.integers(0, 2**53))
        match = Match(self.config, np.random.default_rng(match_seed), None, False, False,
                      self.config.swap_ends)
        self._slot = _AgentSlot(match.strategies[self.team].team)
        match.strategies[self.team] = self._slot
        self._match, self._steps, self._done = match, match.steps(match_seed), False
        self._advance()
        view = self._slot.pending if self._slot.pending is not None else self._view_now()
        self._last = self._obs(view)
        return self._last, self._info()

    def _to_action(self, action: Any) -> Action:
        try:
            d = np.asarray(action["displacement"], dtype=np.float64).reshape(2)
            rot = float(np.asarray(action["rotation"], dtype=np.float64).reshape(-1)[0])
            k = int(action["kick"])
        except (KeyError, TypeError, ValueError, IndexError) as exc:
            raise ValueError(f"not an action of {self.action_space}: {action!r}") from exc
        if not (np.all(np.isfinite(d)) and math.isfinite(rot) and 0 <= k < len(self.kick_names)):
            raise ValueError(f"not an action of {self.action_space}: {action!r}")
        return Action(displacement=(float(d[0]), float(d[1])), rotation=rot,
                      kick=self.kick_names[k])

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """Play ``action`` for the holder, then the match up to the agent's next decision."""
        if self._match is None or self._slot is None:
            raise RuntimeError("call reset() first")
        if self._done:
            raise RuntimeError("the match has ended; call reset()")
        act = self._to_action(action)
        w = self._match.w
        robot, hold = w.holder, w.plan
        if self._slot.pending is not None and robot >= 0 and robot // N_TEAM == self.team \
                and hold is not None and hold.robot == robot:
            # The stand-in's hold was planned when the robot took the ball, from the
            # ball and heading of that moment (as any strategy's plan is, mid-step):
            # the agent's action is applied from the same place (sim.behaviour.make_plan).
            self._match.tally[self.team].no_kick_decisions -= 1
            s = w.sign[self.team]
            dx, dy = act.displacement
            w.plan = Plan(robot, hold.spot_x + s * dx, hold.spot_y + s * dy,
                          wrap(hold.heading + act.rotation), self.kick_names.index(act.kick),
                          act)
        reward = self._advance()
        view = self._slot.pending if self._slot.pending is not None else self._view_now()
        self._last = self._obs(view)
        return self._last, reward, self._done, False, self._info()

    def close(self) -> None:
        """Stop the match in progress, if any."""
        if self._steps is not None:
            self._steps.close()
        self._match = self._steps = None
