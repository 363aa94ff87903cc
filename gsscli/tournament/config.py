"""Tournament configuration: teams, the format, matches, seeds and expectations.

A tournament config is one YAML file (``tournaments/*.yaml`` are the shipped ones)::

    name: GSS vs greedy
    teams:                       # each a sim TeamConfig: name, strategy, kicks, robot
      - {name: GSS, strategy: gss}
      - {name: Greedy, strategy: greedy, kicks: ../kick_tables/aibo_ers7.yaml}
    pairings:                    # either a list of pairings ...
      - teams: [GSS, Greedy]     # the first team's score goes first
        expect: {min_mean_goal_diff: 1.0, max_p_value: 0.05}
    # round_robin: true          # ... or every team against every other, once
    matches: 20                  # per pairing
    paired: true                 # each seed twice, ends swapped (the default)
    seed: 2007                   # the base seed every match's seed derives from
    match: {half_length_s: 300, halves: 2}   # anything of a match config but teams
    workers: 2                   # default: all cores (capped at them)
    match_timeout_s: 120         # wall time a match may take; default: its simulated
                                 # length (halves × half_length_s), at least 60 s
    out: results/my-tournament   # default: results/<file name without .yaml>
    executor: {kind: dask, address: "tcp://10.0.0.5:8786"}   # default {kind: local};
                                 # dask without an address: a LocalCluster of `workers`
    budget: {max_steps: 2e8}     # default 1e8 steps, 1024 MB a process (docs/simulator.md)
    log: {events: true}          # keep each match's event log in <out>/logs/ (default false)
    log: {decisions: true}       # ... with each kick's decision data (gss calibrate)

Teams are :class:`gsscli.sim.config.TeamConfig` — the same block as in a match
config — so a team's strategy and its parameters are written exactly as there; a
team may also be a path to a YAML file holding such a block (``- teams/gss.yaml``).
Paths inside the file (kick tables, robots, field, referee, model) are resolved
against the file's directory; ``out`` is resolved against the working directory,
like any output path on a command line.
"""

from __future__ import annotations

import copy
import hashlib
import json
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import (
    Field,
    ValidationError,
    field_validator,
    model_validator,
)

from gsscli.configs.located import LocatedError, require_mapping
from gsscli.configs.models import MAX_SEED, Budget, FieldConfig, ModelParams, RefereeConfig, Strict
from gsscli.configs.reader import load_yaml, shown
from gsscli.configs.references import Ref, base_context
from gsscli.configs.validation import validate_model
from gsscli.sim.budget import with_budget
from gsscli.sim.config import (
    BehaviourConfig,
    MatchConfig,
    PhysicsConfig,
    TeamConfig,
)
from gsscli.tournament.budget import check_tournament
from gsscli.tournament.settings import Executor, TournamentLog

__all__ = [
    "Executor",
    "Expect",
    "MatchSettings",
    "Pairing",
    "Sprt",
    "TournamentConfig",
    "TournamentLog",
    "config_hash",
    "load_tournament_config",
]

Prob = Annotated[float, Field(ge=0, le=1)]
#: A goal difference a match (bounds of ``expect:``).
GoalDiff = Annotated[float, Field(ge=-1000, le=1000)]


def _like_match(name: str) -> Any:
    """Return the field ``name`` of :class:`MatchConfig`: type bounds, default, description.

    So match settings in a tournament cannot drift from a match config's.
    """
    return copy.copy(MatchConfig.model_fields[name])


class MatchSettings(Strict):
    """What every match of the tournament shares.

    A match config without its teams, seed, ends and log. Field, referee and model
    may be paths to YAML files (each field is copied from the match config's, its
    ``Ref`` marker with it).
    """

    field: FieldConfig = _like_match("field")  # a Ref, like the match config's
    referee: RefereeConfig = _like_match("referee")
    model: ModelParams = _like_match("model")
    physics: PhysicsConfig = _like_match("physics")
    behaviour: BehaviourConfig = _like_match("behaviour")
    half_length_s: float = _like_match("half_length_s")
    halves: int = _like_match("halves")
    dt_s: float = _like_match("dt_s")
    swap_at_half: bool = _like_match("swap_at_half")


    def match_config(self, a: TeamConfig, b: TeamConfig, name: str | None = None) -> MatchConfig:
        """Build the match of ``a`` (team A, listed first) against ``b`` under these settings."""
        shared = {k: getattr(self, k) for k in type(self).model_fields}
        return MatchConfig(name=name, teams=[a, b], **shared)


class Expect(Strict):
    """What a pairing must show for the tournament to pass (exit code 0).

    From the first team's point of view; every bound is optional, at least one is
    required.

    ``min_goal_diff_ci_low`` bounds the lower end of the 95% interval of the mean
    goal difference (``interval``: Student t, BCa bootstrap, or ``auto`` — t below
    20 units, the bootstrap from 20). The p-value is the pairing's two-sided paired
    test (Wilcoxon signed-rank, or the sign test below 10 units); ``max_p_value``
    also requires the difference to favour the first team, so a significant loss
    never passes it. ``sprt: H1`` passes only if the pairing's sequential test
    (its ``sprt:`` block) accepted H1.
    """

    min_mean_goal_diff: GoalDiff | None = None
    min_win_rate: Prob | None = None
    min_goal_diff_ci_low: GoalDiff | None = None
    interval: Literal["auto", "t", "bootstrap"] = "auto"
    max_p_value: Annotated[float, Field(gt=0, le=1)] | None = None
    sprt: Literal["H1"] | None = None

    @model_validator(mode="after")
    def _some_bound(self) -> Expect:
        if all(v is None for v in (self.min_mean_goal_diff, self.min_win_rate,
                                   self.min_goal_diff_ci_low, self.max_p_value, self.sprt)):
            raise ValueError("an expect block needs at least one bound: min_mean_goal_diff, "
                             "min_win_rate, min_goal_diff_ci_low, max_p_value or sprt")
        return self


EloDiff = Annotated[float, Field(ge=-2000, le=2000)]
ErrorRate = Annotated[float, Field(gt=0, lt=0.5)]


class Sprt(Strict):
    """Return a sequential test of the pairing (:mod:`gsscli.tournament.analysis.sprt`).

    H0 ``elo = elo0`` against H1 ``elo = elo1``, in *logistic* Elo (the summary's ``elo``, from
    the score), with error rates ``alpha`` (accepting H1 when H0 holds) and ``beta`` (accepting
    H0 when H1 holds). Play stops at the first seed, in seed order and no earlier than the
    ``min_seeds``-th, at which the log-likelihood ratio crosses a bound; the pairing's
    ``matches`` is the most it plays.
    """

    elo0: EloDiff
    elo1: EloDiff
    alpha: ErrorRate = 0.05
    beta: ErrorRate = 0.05
    min_seeds: Annotated[int, Field(ge=1, le=100_000)] = 8

    @model_validator(mode="after")
    def _ordered(self) -> Sprt:
        if not self.elo0 < self.elo1:
            raise ValueError(f"elo0 must be below elo1 (got {self.elo0}, {self.elo1})")
        return self


class Pairing(Strict):
    """Team A against team B (names from ``teams``); A's score is listed first.

    ``[A, B]`` is shorthand for ``{teams: [A, B]}``.
    """

    teams: tuple[str, str]
    matches: Annotated[int, Field(ge=1, le=100_000)] | None = Field(
        None, description="overrides the tournament's `matches` for this pairing")
    expect: Expect | None = None
    sprt: Sprt | None = None

    @model_validator(mode="before")
    @classmethod
    def _shorthand(cls, data: Any) -> Any:
        return {"teams": data} if isinstance(data, list) else data


class TournamentConfig(Strict):
    """A tournament: seeded matches between strategies, and what they must show."""

    name: Annotated[str, Field(max_length=120)] | None = None
    teams: Annotated[list[Ref[TeamConfig]], Field(min_length=2, max_length=64)]
    pairings: Annotated[list[Pairing], Field(min_length=1, max_length=2016)] | None = None
    round_robin: bool = False
    matches: Annotated[int, Field(ge=1, le=100_000)] = 10
    paired: bool = Field(True, description="play each seed twice, ends swapped")
    seed: Annotated[int, Field(ge=0, le=MAX_SEED)] = 0
    match: MatchSettings = Field(default_factory=MatchSettings)
    workers: Annotated[int, Field(ge=1, le=1024)] | None = None
    match_timeout_s: Annotated[float, Field(gt=0, le=1e6, strict=True)] | None = Field(
        None, description="wall-clock seconds a match may run before it is stopped and "
        "reported (default: the match's simulated length, at least 60 s)")
    out: Annotated[str, Field(min_length=1, max_length=4096)] | None = None
    executor: Executor = Field(default_factory=Executor, description=(
        "where the matches run: {kind: local} (the default) or {kind: dask, address: ...}"))
    budget: Budget = Field(default_factory=Budget, description=(
        "the work the tournament may ask for (max_steps over all matches, max_memory_mb "
        "a process); checked before anything is played"))
    log: TournamentLog = Field(default_factory=TournamentLog, description=(
        "match logs to keep in <out>/logs/ (decisions: true); results are the same"))

    @field_validator("teams")
    @classmethod
    def _unique_names(cls, teams: list[TeamConfig]) -> list[TeamConfig]:
        seen: set[str] = set()
        for i, t in enumerate(teams):
            if t.name in seen:
                raise LocatedError(f"two teams are named '{t.name}'; team names must differ",
                                   (i, "name"))
            seen.add(t.name)
        return teams

    def _check_sprt(self) -> None:
        """Refuse ``expect: {sprt: H1}`` on a pairing without an ``sprt:`` block."""
        for i, p in enumerate(self.pairings or []):
            if p.expect is not None and p.expect.sprt is not None and p.sprt is None:
                raise LocatedError("`expect: {sprt: H1}` needs the pairing's `sprt:` block "
                                   "(elo0, elo1, alpha, beta)", ("pairings", i, "expect", "sprt"))

    @model_validator(mode="after")
    def _format(self) -> TournamentConfig:
        if (self.pairings is None) == (not self.round_robin):
            raise LocatedError("give either `pairings:` (a list of [team A, team B]) or "
                               "`round_robin: true`, not both and not neither",
                               ("round_robin",) if self.round_robin else ("pairings",))
        names = [t.name for t in self.teams]
        seen: set[frozenset[str]] = set()
        for i, p in enumerate(self.pairings or []):
            for j, n in enumerate(p.teams):
                if n not in names:
                    raise LocatedError(f"no team named {shown(n)} (teams: {', '.join(names)})",
                                       ("pairings", i, "teams", j))
            if p.teams[0] == p.teams[1]:
                raise LocatedError(f"a team cannot play itself ('{p.teams[0]}')",
                                   ("pairings", i, "teams", 1))
            if frozenset(p.teams) in seen:
                raise LocatedError(f"{p.teams[0]} and {p.teams[1]} are paired twice; list "
                                   "each pair of teams once", ("pairings", i, "teams"))
            seen.add(frozenset(p.teams))
        self._check_sprt()
        for i, p in enumerate(self.pairings or []):
            if self.paired and self.matches_of(p) % 2:
                raise LocatedError("the paired design plays each seed twice, so matches "
                                   f"must be even (got {self.matches_of(p)})",
                                   ("matches",) if p.matches is None
                                   else ("pairings", i, "matches"))
        if self.paired and self.round_robin and self.matches % 2:
            raise LocatedError("the paired design plays each seed twice, so matches must be "
                               f"even (got {self.matches})", ("matches",))
        self._check_matches()
        return self

    def _check_matches(self) -> None:
        # Cross-field rules of a match (robot size against the field, ...) per pairing.
        for a, b in self.team_pairs():
            try:
                self.match_config(a, b)
            except ValidationError as exc:
                errors = exc.errors(include_url=False)
                msgs = "; ".join(e["msg"].removeprefix("Value error, ") for e in errors)
                raise LocatedError(f"{a.name} vs {b.name}: {msgs}",
                                   self._blamed(a, b, errors[0])) from None

    def _blamed(self, a: TeamConfig, b: TeamConfig, err: Any) -> tuple[str | int, ...]:
        """Where in this file a match's cross-field error is: its team, else ``match``."""
        cause = (err.get("ctx") or {}).get("error")
        loc = cause.loc if isinstance(cause, LocatedError) else ()
        if loc[:1] == ("teams",) and len(loc) > 1 and loc[1] in (0, 1):
            team = (a, b)[int(loc[1])]
            return ("teams", self.teams.index(team), *loc[2:])
        return ("match",)

    def matches_of(self, pairing: Pairing) -> int:
        """Return the matches to play in ``pairing`` (its own count, else the tournament's)."""
        return self.matches if pairing.matches is None else pairing.matches

    def resolved_pairings(self) -> list[Pairing]:
        """Return the pairings in play order.

        A round robin pairs ``teams[i]`` with ``teams[j]`` for every ``i < j``, the
        earlier-listed team first.
        """
        if self.pairings is not None:
            return list(self.pairings)
        names = [t.name for t in self.teams]
        return [Pairing(teams=(a, b)) for i, a in enumerate(names) for b in names[i + 1:]]

    def team(self, name: str) -> TeamConfig:
        """Return the team called ``name``."""
        return next(t for t in self.teams if t.name == name)

    def team_pairs(self) -> list[tuple[TeamConfig, TeamConfig]]:
        """(team A, team B) of every pairing, in play order."""
        return [(self.team(p.teams[0]), self.team(p.teams[1])) for p in self.resolved_pairings()]

    def match_config(self, a: TeamConfig, b: TeamConfig) -> MatchConfig:
        """Build the match config of ``a`` vs ``b`` in this tournament."""
        return self.match.match_config(a, b, name=f"{self.name or 'tournament'}: "
                                       f"{a.name} vs {b.name}")


def config_hash(cfg: TournamentConfig) -> str:
    """SHA-256 of the resolved config, over everything that can change a result.

    ``workers``, ``match_timeout_s``, ``out``, ``executor``, ``budget`` and ``log`` are
    left out: they change where, how fast, whether it may run and what is kept, not what
    is played. Kick tables and other files are hashed by content (they are loaded by now).
    """
    data = cfg.model_dump(mode="json", exclude={"workers", "match_timeout_s", "out", "executor",
                                                "budget", "log"})
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), allow_nan=False)
    return "sha256:" + hashlib.sha256(text.encode()).hexdigest()


def load_tournament_config(path: str | Path, *, seed: int | None = None,
                           max_steps: float | None = None,
                           max_memory_mb: float | None = None) -> TournamentConfig:
    """Load and validate a tournament config, and check its work against its budget.

    Parameters
    ----------
    path
        The YAML file; relative paths inside it are resolved against its directory.
    seed
        Overrides the file's base ``seed`` (``gss tournament --seed``).
    max_steps, max_memory_mb
        Replace the limits of the file's ``budget:`` (``--budget-steps``,
        ``--budget-memory-mb``); the config returned carries the budget applied.

    Raises
    ------
    ConfigError
        For any problem in the file or the files it refers to, with file and line.
    BudgetError
        If the tournament needs more steps or memory than its budget allows.
    """
    path = Path(path)
    data, index = load_yaml(path)
    require_mapping(data, path, index)
    if seed is not None:
        data["seed"] = seed
    cfg = validate_model(TournamentConfig, data, path=path, index=index,
                         context=base_context(path))
    budget = with_budget(cfg.budget, max_steps, max_memory_mb)
    if budget is not cfg.budget:
        cfg = cfg.model_copy(update={"budget": budget})
    check_tournament(cfg, path=path, index=index)
    return cfg
