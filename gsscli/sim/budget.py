"""How much work a match asks for, estimated before it starts, against its budget.

Two numbers are estimated (``docs/simulator.md``, "Budget"):

- **steps**: simulator time steps, ``halves × round(half_length_s / dt_s)`` a match;
  a step costs ~0.1 ms on one core (measured ~10,000 steps/s with the built-ins);
- **memory**: the peak bytes of one process, here the largest decision either
  team's strategy makes. The per-item costs below were measured with
  ``tracemalloc`` (4 vs 4) and rounded up:

  ============  ==========================================================
  ``gss``       grid points × 200 bytes + kicks × ``grid_headings``² × 8 bytes
                (the angular filter kernels); the Monte Carlo filter adds grid
                points × ``mc_samples`` × 280 bytes
  mc-priority   (``n_dir`` + 9 aimed) × kicks × ``n_samples`` × 36 bytes
                (every heading feasible: an upper bound)
  others        greedy and random need next to nothing; a plug-in's own
                arrays are not known and not counted
  ============  ==========================================================

Work beyond :class:`~gsscli.configs.models.Budget` raises :class:`BudgetError`
(exit 2) naming the estimate and how to raise the budget; nothing is played.
The tournament adds its totals in :mod:`gsscli.tournament.budget`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from gsscli.configs.models import Budget, KickTable, ModelParams
from gsscli.configs.reader import NodeIndex
from gsscli.configs.validation import validate_model
from gsscli.errors import BudgetError
from gsscli.strategies import mc_priority

__all__ = ["STEPS_PER_SECOND", "Estimate", "MatchLike", "MatchWithTeams", "TeamLike",
           "check_budget", "decision_bytes", "gss_map_bytes", "match_estimate", "match_steps",
           "with_budget"]

MB = 1024 * 1024
#: Simulator steps a second on one core, measured with the built-in strategies
#: (only to put a time on an estimate in messages).
STEPS_PER_SECOND = 10_000
#: One GSS decision (tracemalloc peaks, tests/tournament/test_budget.py; re-measured
#: when the decision core became compiled kernels, issue 12): ~190 B a grid point (the
#: map's arrays and the scorer's; 188 B on a 100 × 200 grid in the ninth round, where a
#: decision keeps only the scorer's GSS row), the angular filter kernels (n_θ² floats a
#: kick of the table), the radial ones (n_r² floats a kick, kept per grid radius since
#: issue 12's eighth round) and ~273 B a Monte Carlo filter sample.
GSS_BYTES_PER_POINT = 200
GSS_BYTES_PER_KICK_HEADING2 = 8
GSS_BYTES_PER_KICK_RADIUS2 = 8
MC_FILTER_BYTES_PER_SAMPLE = 280


# What an estimate reads of a config; sim.config checks what it loads with this
# module, so it is described here rather than imported.
class TeamLike(Protocol):
    """A team of a config (:class:`gsscli.sim.config.TeamConfig`)."""

    @property
    def name(self) -> str:
        """The team's name."""

    @property
    def strategy(self) -> Any:
        """The team's strategy block (its decision memory depends on it)."""

    @property
    def kicks(self) -> KickTable:
        """The team's kick table."""


class MatchLike(Protocol):
    """The settings of a match.

    These are :class:`gsscli.sim.config.MatchConfig`, and the tournament's ``match:``
    block, which has no teams.
    """

    @property
    def half_length_s(self) -> float:
        """The length of a half (s)."""

    @property
    def halves(self) -> int:
        """The number of halves."""

    @property
    def dt_s(self) -> float:
        """The simulator's time step (s)."""

    @property
    def model(self) -> ModelParams:
        """The model parameters the strategies score with."""


class MatchWithTeams(MatchLike, Protocol):
    """A match config with its two teams."""

    @property
    def teams(self) -> Sequence[TeamLike]:
        """The two teams, team A first."""


@dataclass(frozen=True)
class Estimate:
    """Estimated work: ``steps`` in all and the ``memory_bytes`` peak of one process.

    Each comes with the reason (``steps_why``, ``memory_why``) a message shows.
    """

    steps: float
    memory_bytes: float
    steps_why: str
    memory_why: str


def match_steps(half_length_s: float, halves: int, dt_s: float) -> int:
    """Time steps of one match (as :func:`gsscli.sim.match.play_match` counts them)."""
    return halves * round(half_length_s / dt_s)


def gss_map_bytes(model: ModelParams, n_kicks: int) -> float:
    """Peak bytes of one GSS decision map (:func:`gsscli.model.decision.decide`)."""
    points = model.grid_radii * model.grid_headings
    total = (points * GSS_BYTES_PER_POINT
             + n_kicks * model.grid_headings ** 2 * GSS_BYTES_PER_KICK_HEADING2
             + n_kicks * model.grid_radii ** 2 * GSS_BYTES_PER_KICK_RADIUS2)
    if model.filter == "montecarlo":
        total += points * model.mc_samples * MC_FILTER_BYTES_PER_SAMPLE
    return float(total)


def decision_bytes(team: TeamLike, model: ModelParams) -> tuple[float, str]:
    """Peak bytes of one decision of ``team``'s strategy, and what it is made of."""
    spec: Any = team.strategy
    n_kicks = len(team.kicks.kicks)
    name = spec.strategy
    if name == "gss":
        return gss_map_bytes(model, n_kicks), (
            f"team {team.name} (gss): a decision map of {model.grid_radii} × "
            f"{model.grid_headings} points, {n_kicks} kicks"
            + (f", {model.mc_samples} Monte Carlo samples a point"
               if model.filter == "montecarlo" else ""))
    if name == "mc-priority":
        return float(mc_priority.decision_bytes(spec, n_kicks)), (
            f"team {team.name} (mc-priority): n_dir {spec.n_dir}"
            f"{f' + {mc_priority.MAX_AIMED} aimed' if spec.aimed else ''} × {n_kicks} kicks × "
            f"n_samples {spec.n_samples}")
    return 0.0, f"team {team.name} ({name}): not estimated"


def match_estimate(cfg: MatchWithTeams, matches: int = 1) -> Estimate:
    """Estimate the work of ``matches`` matches of ``cfg``."""
    steps = matches * match_steps(cfg.half_length_s, cfg.halves, cfg.dt_s)
    per_team = [decision_bytes(t, cfg.model) for t in cfg.teams]
    memory, why = max(per_team, key=lambda item: item[0])
    count = f"{matches:,} matches × " if matches != 1 else ""
    return Estimate(float(steps), memory,
                    f"{count}{cfg.halves} halves × {cfg.half_length_s:g} s / dt_s {cfg.dt_s:g} s",
                    why)


def _round_up(x: float) -> str:
    """``x`` rounded up to two significant digits, written as a YAML/CLI number."""
    if x <= 0:
        return "1"
    exp = math.floor(math.log10(x)) - 1
    digits = math.ceil(x / 10**exp - 1e-9)  # two digits, 10..100
    if exp < 0:
        return f"{digits * 10**exp:.{-exp}f}"
    if exp + 2 <= 9:
        return str(digits * 10**exp)
    return f"{digits / 10:g}e{exp + 1}"


def _duration(steps: float) -> str:
    hours = steps / STEPS_PER_SECOND / 3600
    return f"{hours:,.1f} CPU-hours" if hours >= 1 else f"{hours * 60:,.0f} CPU-minutes"


def check_budget(est: Estimate, budget: Budget, *, what: str, path: str | Path | None = None,
                 index: NodeIndex | None = None) -> None:
    """Refuse ``est`` if it is beyond ``budget``.

    Raises
    ------
    BudgetError
        One line per exceeded limit: the estimate, the budget, how to raise it.
    """
    lines: list[str] = []
    if est.steps > budget.max_steps:
        need = _round_up(est.steps)
        lines.append(
            f"{what} needs about {est.steps:.3g} simulator steps ({est.steps_why}; "
            f"~{_duration(est.steps)}), over the budget of {budget.max_steps:.3g} steps; "
            f"to allow it, set `budget: {{max_steps: {need}}}` in the config or pass "
            f"--budget-steps {need}")
    mb = est.memory_bytes / MB
    if mb > budget.max_memory_mb:
        need = _round_up(mb)
        lines.append(
            f"{what} needs about {mb:,.0f} MB of memory in one process ({est.memory_why}), "
            f"over the budget of {budget.max_memory_mb:g} MB; to allow it, set "
            f"`budget: {{max_memory_mb: {need}}}` in the config or pass "
            f"--budget-memory-mb {need}")
    if not lines:
        return
    pos = index.locate_key(("budget",)) if index is not None else None
    where = ":".join([str(path), *map(str, pos)]) if pos and path is not None else \
        (str(path) if path is not None else "")
    prefix = f"{where}: budget: " if where else "budget: "
    raise BudgetError([prefix + line for line in lines], path=path)


def with_budget(budget: Budget, max_steps: float | None = None,
                max_memory_mb: float | None = None) -> Budget:
    """Return ``budget`` with the limits given replacing the config's.

    The limits come from ``--budget-steps`` and ``--budget-memory-mb``; ConfigError if
    a value is out of range.
    """
    changes = {k: v for k, v in (("max_steps", max_steps), ("max_memory_mb", max_memory_mb))
               if v is not None}
    if not changes:
        return budget
    data = {**budget.model_dump(), **changes}
    return validate_model(Budget, data, path="--budget", index=None)
