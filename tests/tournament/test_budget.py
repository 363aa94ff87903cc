"""The work budget (issue 9 item 3): estimates computed from the config alone, work
beyond the budget refused before anything runs (BudgetError, exit 2, with the
estimate and how to raise it), raising it by config or option, and the lazy plan."""

from __future__ import annotations

import inspect
import tracemalloc
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from gsscli.cli import app
from gsscli.configs.models import DEFAULT_MAX_MEMORY_MB, DEFAULT_MAX_STEPS, ModelParams
from gsscli.errors import BudgetError, exit_code
from gsscli.model.team import TeamContext
from gsscli.sim.budget import (
    GSS_BYTES_PER_KICK_HEADING2,
    GSS_BYTES_PER_KICK_RADIUS2,
    GSS_BYTES_PER_POINT,
    MB,
    MC_FILTER_BYTES_PER_SAMPLE,
    gss_map_bytes,
    match_estimate,
    match_steps,
)
from gsscli.sim.config import MatchConfig, load_match_config
from gsscli.strategies.base import WorldView
from gsscli.strategies.mc_priority import (
    BYTES_PER_SAMPLE,
    MCPriorityParams,
    MCPriorityStrategy,
    decision_bytes,
)
from gsscli.tournament.analysis.stats import mean_ci_bootstrap
from gsscli.tournament.budget import BOOTSTRAP_RESAMPLES, tournament_estimate
from gsscli.tournament.config import TournamentConfig, config_hash, load_tournament_config
from gsscli.tournament.plan import make_plan
from gsscli.tournament.runner import run_tournament

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()


def write(tmp_path: Path, text: str, name: str = "t.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def big_round_robin(teams: int = 64, matches: int = 100_000) -> str:
    rows = "".join(f"  - {{name: T{i}, strategy: greedy}}\n" for i in range(teams))
    return f"teams:\n{rows}round_robin: true\nmatches: {matches}\n"


def _kicks(n: int) -> str:
    return "".join(f"      - {{name: k{i}, mu_r: 1.0, mu_theta_deg: {i}, sigma_r: 0.1, "
                   "sigma_theta_deg: 5}\n" for i in range(n))


MC_MAX = ("teams:\n"
          "  - name: MC\n"
          "    strategy: {strategy: mc-priority, n_dir: 360, n_samples: 4096}\n"
          "    kicks:\n      name: many\n      kicks:\n" + _kicks(64) +
          "  - {name: G, strategy: greedy}\n")


# --- estimates -------------------------------------------------------------------------


def test_steps_are_matches_times_halves_times_steps_a_half() -> None:
    cfg = TournamentConfig.model_validate({
        "teams": [{"name": "A", "strategy": "gss"}, {"name": "B", "strategy": "greedy"},
                  {"name": "C", "strategy": "random"}],
        "pairings": [{"teams": ["A", "B"], "matches": 6}, ["A", "C"]], "matches": 4,
        "match": {"half_length_s": 30, "halves": 3, "dt_s": 0.1}})
    assert match_steps(30, 3, 0.1) == 900
    assert tournament_estimate(cfg).steps == (6 + 4) * 900
    mc = MatchConfig.model_validate({"teams": [{"name": "A", "strategy": "gss"},
                                               {"name": "B", "strategy": "greedy"}],
                                     "half_length_s": 10, "dt_s": 0.05})
    assert match_estimate(mc).steps == 2 * 200


def test_memory_is_the_largest_decision() -> None:
    params = MCPriorityParams(n_dir=10, n_samples=20)
    assert decision_bytes(params, 7) == (10 + 9) * 7 * 20 * BYTES_PER_SAMPLE  # 9: aimed headings
    model = ModelParams(grid_radii=10, grid_headings=20)
    map_bytes = (200 * GSS_BYTES_PER_POINT + 7 * 20**2 * GSS_BYTES_PER_KICK_HEADING2
                 + 7 * 10**2 * GSS_BYTES_PER_KICK_RADIUS2)
    assert gss_map_bytes(model, 7) == map_bytes
    mc = ModelParams(grid_radii=10, grid_headings=20, filter="montecarlo", mc_samples=5)
    assert gss_map_bytes(mc, 7) == map_bytes + 200 * 5 * MC_FILTER_BYTES_PER_SAMPLE
    cfg = MatchConfig.model_validate({"teams": [
        {"name": "A", "strategy": {"strategy": "mc-priority", "n_dir": 10, "n_samples": 20}},
        {"name": "B", "strategy": "greedy"}]})
    est = match_estimate(cfg)
    assert est.memory_bytes == (10 + 9) * 7 * 20 * BYTES_PER_SAMPLE
    assert "mc-priority" in est.memory_why


def _peak(fn: object) -> int:
    tracemalloc.start()
    try:
        fn()  # type: ignore[operator]
        return tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()


VIEW = WorldView(ball=np.array([0.5, 0.2]),
                 own=np.array([[-2.4, 0, 0], [0.4, 0.2, 0], [0.2, -1, 0.5], [-1, 0.8, 0]]),
                 opponents=np.array([[2.4, 0.8, 3.1], [1.2, 0.4, -0.5], [-0.6, -0.7, 3.1],
                                     [-1.5, 0.1, 3.1]]),
                 holder=1)


def test_the_mc_priority_estimate_bounds_its_measured_peak() -> None:
    # If evaluate() starts holding more arrays, the estimate (and so the budget) lies.
    team = TeamContext()
    team.model, team.kick_arrays  # noqa: B018  (built before measuring)
    # The rules that ask every sample who reaches it (the first reading's): the worst case.
    params = MCPriorityParams(n_dir=48, n_samples=512, min_gain_m=None, intercept_radius_m=0)
    strategy = MCPriorityStrategy(team, params)
    measured = _peak(lambda: strategy.decide(VIEW, np.random.default_rng(1)))
    estimate = decision_bytes(params, len(team.kicks.kicks))
    assert 0.6 * estimate <= measured <= estimate


@pytest.mark.parametrize("flt", ["gaussian", "montecarlo"])
def test_the_gss_estimate_bounds_its_measured_peak(flt: str) -> None:
    from gsscli.model.decision import decide

    params = ModelParams(grid_radii=100, grid_headings=200, filter=flt, mc_samples=50)
    team = TeamContext(params=params)
    team.model, team.kick_arrays  # noqa: B018  (built before measuring)
    measured = _peak(lambda: decide(team, VIEW, rng=np.random.default_rng(1)))
    estimate = gss_map_bytes(params, len(team.kicks.kicks))
    assert 0.6 * estimate <= measured <= estimate


def test_the_bootstrap_resamples_are_those_of_the_statistics() -> None:
    default = inspect.signature(mean_ci_bootstrap).parameters["n_resamples"].default
    assert default == BOOTSTRAP_RESAMPLES


# --- refusing ---------------------------------------------------------------------------


def test_a_huge_round_robin_is_refused_with_its_estimate(tmp_path: Path) -> None:
    path = write(tmp_path, big_round_robin())
    with pytest.raises(BudgetError) as info:
        load_tournament_config(path)
    err = info.value
    assert exit_code(err) == 2
    text = "\n".join(err.lines)
    assert text.startswith(f"{path}: budget: this tournament needs about 4.84e+12 simulator "
                           "steps (201,600,000 matches × 2 halves")
    assert "--budget-steps 4.9e12" in text and "max_steps: 4.9e12" in text
    assert "MB of memory" in text and "--budget-memory-mb" in text  # the results, too


def test_validate_reports_the_budget_and_exits_2(tmp_path: Path) -> None:
    path = write(tmp_path, big_round_robin())
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2, result.output
    assert "budget: this tournament needs about" in result.stderr
    assert "Traceback" not in result.output


def test_the_tournament_command_refuses_before_playing(tmp_path: Path) -> None:
    path = write(tmp_path, big_round_robin(teams=4))
    out = tmp_path / "out"
    result = runner.invoke(app, ["tournament", str(path), "--out", str(out), "--json"])
    assert result.exit_code == 2, result.output
    assert "budget:" in result.stderr and result.stdout == ""
    assert not out.exists()


def test_mc_priority_at_its_maximum_is_refused_for_memory(tmp_path: Path) -> None:
    path = write(tmp_path, MC_MAX, "m.yaml")
    with pytest.raises(BudgetError) as info:
        load_match_config(path)
    (line,) = info.value.lines
    need = (360 + 9) * 64 * 4096 * BYTES_PER_SAMPLE / MB
    assert f"needs about {need:,.0f} MB of memory in one process (team MC (mc-priority): " \
           "n_dir 360 + 9 aimed × 64 kicks × n_samples 4096)" in line
    assert f"over the budget of {DEFAULT_MAX_MEMORY_MB:g} MB" in line
    # Raised in the file, it loads (nothing is played by loading).
    raised = write(tmp_path, MC_MAX + "budget: {max_memory_mb: 40000}\n", "r.yaml")
    assert load_match_config(raised).budget.max_memory_mb == 40000


def test_a_tiny_time_step_over_long_halves_is_refused(tmp_path: Path) -> None:
    text = ("teams: [{name: A, strategy: gss}, {name: B, strategy: greedy}]\n"
            "halves: 8\nhalf_length_s: 36000\ndt_s: 0.0001\n")
    result = runner.invoke(app, ["match", str(write(tmp_path, text, "m.yaml")), "--json"])
    assert result.exit_code == 2, result.output
    assert "needs about 2.88e+09 simulator steps (8 halves × 36000 s / dt_s 0.0001 s" \
        in result.stderr


def test_the_budget_options_raise_the_budget(tmp_path: Path) -> None:
    text = ("teams: [{name: A, strategy: greedy}, {name: B, strategy: random}]\n"
            "half_length_s: 1\ndt_s: 0.05\nbudget: {max_steps: 10}\n")
    path = write(tmp_path, text, "m.yaml")
    refused = runner.invoke(app, ["match", str(path), "--json"])
    assert refused.exit_code == 2 and "needs about 40 simulator steps" in refused.stderr
    assert "--budget-steps 40" in refused.stderr
    played = runner.invoke(app, ["match", str(path), "--json", "--budget-steps", "40"])
    assert played.exit_code == 0, played.output
    bad = runner.invoke(app, ["match", str(path), "--budget-steps", "0"])
    assert bad.exit_code == 2


def test_the_runner_refuses_an_over_budget_config(tmp_path: Path) -> None:
    cfg = TournamentConfig.model_validate(
        {"teams": [{"name": "A", "strategy": "greedy"}, {"name": "B", "strategy": "random"}],
         "pairings": [["A", "B"]], "matches": 2, "match": {"half_length_s": 1},
         "budget": {"max_steps": 79}})
    with pytest.raises(BudgetError):
        run_tournament(cfg, tmp_path / "out", workers=1)
    assert not (tmp_path / "out").exists()


def test_the_budget_option_replaces_the_files_value(tmp_path: Path) -> None:
    path = write(tmp_path, big_round_robin(teams=2, matches=10) + "budget: {max_steps: 10}\n")
    with pytest.raises(BudgetError):
        load_tournament_config(path)
    cfg = load_tournament_config(path, max_steps=240_000)
    assert cfg.budget.max_steps == 240_000


def test_the_budget_is_not_part_of_the_config_hash(tmp_path: Path) -> None:
    plain = load_tournament_config(write(tmp_path, big_round_robin(2, 10)))
    raised = load_tournament_config(
        write(tmp_path, big_round_robin(2, 10) + "budget: {max_steps: 1e9}\n", "b.yaml"))
    assert config_hash(plain) == config_hash(raised)


@pytest.mark.parametrize("path", sorted((ROOT / "tournaments").glob("*.yaml")),
                         ids=lambda p: p.name)
def test_shipped_tournaments_are_within_the_default_budget(path: Path) -> None:
    cfg = load_tournament_config(path)
    est = tournament_estimate(cfg)
    assert est.steps <= DEFAULT_MAX_STEPS and est.memory_bytes <= DEFAULT_MAX_MEMORY_MB * MB


def test_shipped_match_config_is_within_the_default_budget() -> None:
    est = match_estimate(load_match_config(ROOT / "configs" / "match.yaml"))
    assert est.steps == 24_000 and est.memory_bytes <= DEFAULT_MAX_MEMORY_MB * MB


# --- the lazy plan ----------------------------------------------------------------------


def test_the_plan_of_two_hundred_million_matches_is_never_materialised() -> None:
    teams = [{"name": f"T{i}", "strategy": "greedy"} for i in range(64)]
    cfg = TournamentConfig.model_validate({"teams": teams, "round_robin": True,
                                           "matches": 100_000})
    tracemalloc.start()
    try:
        plan = make_plan(cfg)
        specs = plan.specs()
        assert len(specs) == plan.total == 2016 * 100_000
        assert specs[-1] == plan.spec(2015, 99_999)
        assert specs[123_456_789] == plan.spec(1234, 56_789)
        first = next(iter(specs))
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert first == plan.spec(0, 0)
    assert peak < 20 * MB  # a list of the specs would take tens of gigabytes


def test_the_lazy_plan_is_the_old_list() -> None:
    cfg = TournamentConfig.model_validate({
        "teams": [{"name": "A", "strategy": "gss"}, {"name": "B", "strategy": "greedy"},
                  {"name": "C", "strategy": "random"}],
        "pairings": [{"teams": ["A", "B"], "matches": 6}, ["A", "C"], ["B", "C"]],
        "matches": 4})
    plan = make_plan(cfg)
    old = [plan.spec(p.index, m) for p in plan.pairings for m in range(p.matches)]
    specs = plan.specs()
    assert list(specs) == old and len(specs) == len(old) == 14
    assert [specs[i] for i in range(-14, 14)] == old + old
    assert specs[3:9] == old[3:9] and specs[::-5] == old[::-5]
    assert list(reversed(specs)) == old[::-1]
    with pytest.raises(IndexError):
        specs[14]
