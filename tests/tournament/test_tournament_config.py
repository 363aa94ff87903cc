"""Tournament configs: the shipped files, the format rules, errors at file:line, the
hash that guards --resume, and the seed derivation of the plan."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from gsscli.configs.kinds import validate_file
from gsscli.errors import ConfigError
from gsscli.sim.config import MatchConfig
from gsscli.strategies import BUILTIN
from gsscli.tournament.config import (
    MatchSettings,
    TournamentConfig,
    config_hash,
    load_tournament_config,
)
from gsscli.tournament.plan import make_plan, match_seed

ROOT = Path(__file__).resolve().parents[2]
SHIPPED = sorted((ROOT / "tournaments").glob("*.yaml"))

BASE = """\
name: t
teams:
  - {name: A, strategy: gss}
  - {name: B, strategy: greedy}
  - {name: C, strategy: greedy}
pairings:
  - teams: [A, B]
    expect: {min_mean_goal_diff: 1.0}
  - [A, C]
matches: 4
seed: 3
match: {half_length_s: 30}
"""


def write(tmp_path: Path, text: str, name: str = "t.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def errors(tmp_path: Path, text: str) -> str:
    with pytest.raises(ConfigError) as info:
        load_tournament_config(write(tmp_path, text))
    return "\n".join(info.value.lines)


# --- shipped files ------------------------------------------------------------------


def _strategies_in(path: Path) -> set[str]:
    import yaml

    data = yaml.safe_load(path.read_text(encoding="utf-8"))
    out = set()
    for team in data["teams"]:
        s = team["strategy"]
        out.add(s if isinstance(s, str) else s.get("name") or s.get("strategy"))
    return out


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.name)
def test_shipped_tournaments_validate(path: Path) -> None:
    # A shipped tournament naming an unknown strategy is a failure, not a skip. A
    # plug-in reference (`file.py:Class`) must load: load_tournament_config checks it.
    missing = {s for s in _strategies_in(path) - set(BUILTIN) if ":" not in s}
    assert not missing, f"{path.name}: unknown strategies {sorted(missing)}"
    cfg = load_tournament_config(path)
    assert validate_file(path).name == "tournament"
    assert make_plan(cfg).total > 0


def test_shipped_set_is_the_issue_s() -> None:
    assert {p.name for p in SHIPPED} >= {"paper-table1.yaml", "ladder.yaml",
                                         "ci-regression.yaml"}


def test_paper_table1_is_ten_full_length_seeds() -> None:
    path = ROOT / "tournaments" / "paper-table1.yaml"
    assert "mc-priority" in BUILTIN
    cfg = load_tournament_config(path)
    plan = make_plan(cfg)
    assert [p.teams for p in plan.pairings] == [("GSS", "MC-priority")]
    assert plan.total == 10 and not plan.paired
    assert cfg.match.half_length_s == 600 and cfg.match.halves == 2
    specs = plan.specs()
    assert len({s.seed for s in specs}) == 10  # ten seeds, not five pairs
    assert [s.swap_ends for s in specs] == [m % 2 == 1 for m in range(10)]


def test_ci_regression_has_expectations_on_every_pairing() -> None:
    path = ROOT / "tournaments" / "ci-regression.yaml"
    assert _strategies_in(path) <= set(BUILTIN)
    cfg = load_tournament_config(path)
    assert all(p.expect is not None and p.expect.max_p_value == 0.05
               for p in cfg.resolved_pairings())


# --- the format -----------------------------------------------------------------------


def test_pairings_shorthand_counts_and_settings(tmp_path: Path) -> None:
    cfg = load_tournament_config(write(tmp_path, BASE))
    pairs = cfg.resolved_pairings()
    assert [p.teams for p in pairs] == [("A", "B"), ("A", "C")]
    assert pairs[0].expect is not None and pairs[1].expect is None
    mc = cfg.match_config(*cfg.team_pairs()[1])
    assert isinstance(mc, MatchConfig)
    assert (mc.teams[0].name, mc.teams[1].name, mc.half_length_s, mc.halves) == ("A", "C", 30, 2)


def test_round_robin_pairs_every_two_teams_once(tmp_path: Path) -> None:
    text = BASE.replace("pairings:\n  - teams: [A, B]\n    expect: {min_mean_goal_diff: 1.0}\n"
                        "  - [A, C]\n", "round_robin: true\n")
    cfg = load_tournament_config(write(tmp_path, text))
    assert [p.teams for p in cfg.resolved_pairings()] == [("A", "B"), ("A", "C"), ("B", "C")]


def test_match_settings_mirror_match_config() -> None:
    # Same names, defaults and bounds as a match config: one can't drift from the other.
    for name, f in MatchSettings.model_fields.items():
        m = MatchConfig.model_fields[name]
        assert f.annotation == m.annotation and f.metadata == m.metadata, name
        assert getattr(MatchSettings(), name) == m.get_default(call_default_factory=True), name
    with pytest.raises(ValueError, match="less than or equal"):
        MatchSettings(half_length_s=1e9)  # MatchConfig's bound, not one of ours


@pytest.mark.parametrize(("old", "new", "expected"), [
    ("  - [A, C]\n", "  - [A, D]\n", "no team named 'D'"),
    ("  - [A, C]\n", "  - [C, C]\n", "cannot play itself"),
    ("  - [A, C]\n", "  - [B, A]\n", "paired twice"),
    ("matches: 4\n", "matches: 5\n", "matches must be even"),
    ("matches: 4\n", "matches: 4\nround_robin: true\n", "not both"),
    ("  - {name: C, strategy: greedy}\n", "  - {name: A, strategy: greedy}\n",
     "two teams are named 'A'"),
])
def test_format_errors(tmp_path: Path, old: str, new: str, expected: str) -> None:
    assert old in BASE
    assert expected in errors(tmp_path, BASE.replace(old, new, 1))


def test_errors_name_file_line_and_field(tmp_path: Path) -> None:
    msg = errors(tmp_path, BASE.replace("match: {half_length_s: 30}",
                                        "match: {half_length_s: -30}"))
    assert msg.startswith(f"{tmp_path / 't.yaml'}:12:") and "match.half_length_s" in msg
    msg = errors(tmp_path, BASE.replace("matches: 4", "matchs: 4"))
    assert ":10:1: matchs: unknown key, did you mean 'matches'?" in msg
    msg = errors(tmp_path, BASE.replace("{min_mean_goal_diff: 1.0}", "{max_p_value: 2}"))
    assert ":8:" in msg and "pairings[0].expect.max_p_value" in msg
    msg = errors(tmp_path, BASE.replace("{min_mean_goal_diff: 1.0}", "{interval: t}"))
    assert "needs at least one bound" in msg


def test_missing_kick_table_is_reported_at_its_line(tmp_path: Path) -> None:
    text = BASE.replace("  - {name: B, strategy: greedy}\n",
                        "  - {name: B, strategy: greedy, kicks: nowhere.yaml}\n")
    msg = errors(tmp_path, text)
    assert ":4:" in msg and "teams[1].kicks: no such file 'nowhere.yaml'" in msg


def test_relative_files_resolve_against_the_config(tmp_path: Path) -> None:
    sub = tmp_path / "sub"
    sub.mkdir()
    (tmp_path / "robot.yaml").write_text("speed_m_s: 0.3\n", encoding="utf-8")
    text = BASE.replace("  - {name: B, strategy: greedy}\n",
                        "  - {name: B, strategy: greedy, robot: ../robot.yaml}\n")
    cfg = load_tournament_config(write(sub, text))
    assert cfg.team("B").robot.speed_m_s == 0.3


def test_team_from_a_file(tmp_path: Path) -> None:
    (tmp_path / "teams").mkdir()
    (tmp_path / "robot.yaml").write_text("radius_m: 0.1\n", encoding="utf-8")
    (tmp_path / "teams" / "c.yaml").write_text(
        "name: C\nstrategy: greedy\nrobot: ../robot.yaml\n", encoding="utf-8")
    text = BASE.replace("  - {name: C, strategy: greedy}\n", "  - teams/c.yaml\n")
    cfg = load_tournament_config(write(tmp_path, text))
    assert cfg.team("C").robot.radius_m == 0.1  # resolved against the team file
    msg = errors(tmp_path, BASE.replace("  - {name: C, strategy: greedy}\n",
                                        "  - teams/none.yaml\n"))
    assert ":5:" in msg and "teams[2]: no such file 'teams/none.yaml'" in msg


def test_hash_ignores_workers_and_out_but_not_seed(tmp_path: Path) -> None:
    base = load_tournament_config(write(tmp_path, BASE))
    other = load_tournament_config(write(tmp_path, BASE + "workers: 3\nout: elsewhere\n",
                                         "u.yaml"))
    assert config_hash(base) == config_hash(other)
    assert config_hash(load_tournament_config(tmp_path / "t.yaml", seed=4)) != config_hash(base)
    changed = BASE.replace("half_length_s: 30", "half_length_s: 31")
    assert config_hash(load_tournament_config(write(tmp_path, changed, "v.yaml"))) \
        != config_hash(base)


# --- the plan and its seeds -------------------------------------------------------------


def _cfg(**kw: object) -> TournamentConfig:
    data: dict[str, object] = {"teams": [{"name": n, "strategy": "greedy"} for n in "ABC"],
                               "pairings": [["A", "B"], ["A", "C"]], "matches": 4, "seed": 11}
    data.update(kw)
    return TournamentConfig.model_validate(data)


def test_seed_is_the_documented_seedsequence() -> None:
    import hashlib

    def key(name: str) -> int:
        return int.from_bytes(hashlib.sha256(name.encode()).digest()[:8], "big")

    ss = np.random.SeedSequence(11, spawn_key=(0, key("A"), key("B"), 1))
    expected = int(ss.generate_state(1, np.uint64)[0]) >> 11
    assert match_seed(11, "A", "B", 1) == expected
    assert expected < 2**53


def test_paired_design_shares_a_seed_and_swaps_ends() -> None:
    specs = make_plan(_cfg()).specs()
    ab = [s for s in specs if s.pairing == 0]
    assert [s.unit for s in ab] == [0, 0, 1, 1]
    assert [s.swap_ends for s in ab] == [False, True, False, True]
    assert ab[0].seed == ab[1].seed != ab[2].seed == ab[3].seed
    unpaired = [s for s in make_plan(_cfg(paired=False)).specs() if s.pairing == 0]
    assert len({s.seed for s in unpaired}) == 4
    assert [s.swap_ends for s in unpaired] == [False, True, False, True]


def test_seeds_do_not_depend_on_other_pairings_or_order() -> None:
    def seeds(cfg: TournamentConfig, teams: tuple[str, str]) -> list[int]:
        plan = make_plan(cfg)
        p = next(p for p in plan.pairings if p.teams == teams)
        return [plan.spec(p.index, m).seed for m in range(p.matches)]

    full = _cfg()
    alone = _cfg(pairings=[["A", "C"]])
    reordered = _cfg(pairings=[["A", "C"], ["A", "B"]])
    assert seeds(full, ("A", "C")) == seeds(alone, ("A", "C")) == seeds(reordered, ("A", "C"))
    assert seeds(full, ("A", "B")) != seeds(full, ("A", "C"))
    assert seeds(_cfg(seed=12), ("A", "C")) != seeds(full, ("A", "C"))


def test_plan_round_trips_through_json() -> None:
    import json

    plan = make_plan(_cfg(pairings=[{"teams": ["A", "B"], "matches": 2,
                                     "expect": {"min_win_rate": 0.6}}, ["A", "C"]]))
    again = type(plan).from_dict(json.loads(json.dumps(plan.to_dict())))
    assert again == plan
    assert [p.matches for p in plan.pairings] == [2, 4]
    assert plan.total == 6


def test_config_module_imports_no_runner() -> None:
    # `gss validate` imports the config module (to register the kind): it must not
    # drag the process pool and the statistics in with it.
    import subprocess
    import sys

    code = ("import sys, gsscli.tournament.config; "
            "print(sorted(m for m in ('gsscli.tournament.runner', 'gsscli.tournament.summary',"
            " 'concurrent.futures.process') if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "[]"
