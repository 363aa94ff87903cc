"""The shipped config files: each validates, and each repeats the code's defaults,
which are the paper's values (``spec/gss.md`` "Inputs", ``spec/kicks.md``)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest
from pydantic import BaseModel

from gsscli.api import load_situation
from gsscli.configs.kinds import KINDS, detect_kind, validate_file
from gsscli.configs.models import (
    FieldConfig,
    KickTable,
    ModelParams,
    RefereeConfig,
    RobotConfig,
    default_kick_table,
)
from gsscli.configs.reader import load_yaml
from gsscli.configs.validation import load_model

ROOT = Path(__file__).resolve().parents[2]
CONFIGS = ROOT / "configs"
KICK_TABLES = ROOT / "kick_tables"
SITUATIONS = CONFIGS / "situations"

SHIPPED = sorted([*CONFIGS.rglob("*.yaml"), *CONFIGS.rglob("*.yml"), *KICK_TABLES.glob("*.yaml"),
                  *(ROOT / "tournaments").glob("*.yaml")])

# Folder names that say which kind their files are (plural folder → singular kind).
FOLDER_KINDS = {"situations": "situation", "kick_tables": "kicks", "matches": "match",
                "tournaments": "tournament", "strategies": "strategy"}


def _rel(path: Path) -> str:
    return str(path.relative_to(ROOT))


def expected_kind(path: Path) -> str:
    """The kind a shipped file is meant to be: from its folder or name, else from its keys.

    A shipped file that is no registered kind, or whose keys name none, fails the test
    (ConfigError); it is never skipped. A file detected from its keys must then pass
    that kind's full validation, so a missing required key fails too.
    """
    if path.parent.name in FOLDER_KINDS:
        return FOLDER_KINDS[path.parent.name]
    if path.stem in KINDS:
        return path.stem
    data, _ = load_yaml(path)
    return detect_kind(path, data).name


def test_there_are_shipped_configs_to_check() -> None:
    names = {_rel(p) for p in SHIPPED}
    for must in ("configs/field.yaml", "configs/referee.yaml", "configs/robot.yaml",
                 "configs/model.yaml", "kick_tables/aibo_ers7.yaml"):
        assert must in names
    assert len(list(SITUATIONS.glob("*.yaml"))) >= 1


@pytest.mark.parametrize("path", SHIPPED, ids=_rel)
def test_shipped_file_validates_as_its_kind(path: Path) -> None:
    kind = expected_kind(path)
    assert kind in KINDS, f"{_rel(path)}: kind {kind} is not registered"
    detected = validate_file(path)  # raises ConfigError, with file:line, if the file is bad
    assert detected.name == kind, f"{_rel(path)} detected as {detected.name}, meant {kind}"
    # The explicit --kind path must agree.
    assert validate_file(path, kind).name == kind


# --------------------------------------------------------------------- files == defaults

@pytest.mark.parametrize(
    ("path", "model", "default"),
    [
        pytest.param(CONFIGS / "field.yaml", FieldConfig, FieldConfig(), id="field"),
        pytest.param(CONFIGS / "referee.yaml", RefereeConfig, RefereeConfig(), id="referee"),
        pytest.param(CONFIGS / "robot.yaml", RobotConfig, RobotConfig(), id="robot"),
        pytest.param(CONFIGS / "model.yaml", ModelParams, ModelParams(), id="model"),
        pytest.param(KICK_TABLES / "aibo_ers7.yaml", KickTable, default_kick_table(),
                     id="aibo_ers7"),
    ],
)
def test_shipped_config_equals_code_default(path: Path, model: type[BaseModel],
                                            default: BaseModel) -> None:
    loaded = load_model(model, path)
    assert loaded == default, (
        f"{_rel(path)} differs from {model.__name__}() in: "
        + ", ".join(k for k in type(default).model_fields
                    if getattr(loaded, k) != getattr(default, k))
    )


def test_shipped_config_files_set_every_field_explicitly() -> None:
    # A file that leaves a key out still equals the default; the shipped files are
    # documentation, so each spells out every value.
    for path, model in [(CONFIGS / "field.yaml", FieldConfig),
                        (CONFIGS / "referee.yaml", RefereeConfig),
                        (CONFIGS / "robot.yaml", RobotConfig),
                        (CONFIGS / "model.yaml", ModelParams)]:
        data, _ = load_yaml(path)
        missing = set(model.model_fields) - set(data)
        assert not missing, f"{_rel(path)} leaves out {sorted(missing)}"


@pytest.mark.parametrize("path", sorted(SITUATIONS.glob("*.yaml")), ids=_rel)
def test_shipped_situation_uses_the_default_configs(path: Path) -> None:
    team = load_situation(path).team
    assert team.field == FieldConfig()
    assert team.referee == RefereeConfig()
    assert team.robot == RobotConfig()
    assert team.params == ModelParams()
    assert team.kicks == default_kick_table()
    assert team.kicks_opp == default_kick_table()


# --------------------------------------------------------------------- the kick table

SPEC_KICKS = {  # spec/kicks.md: name → (μ_r m, μ_θ °, σ_r m, σ_θ °)
    "forward": (2.20, 0, 0.78, 14.6),
    "soft-forward": (0.60, 0, 0.15, 8),
    "head-left": (1.20, 75, 0.30, 15),
    "head-right": (1.20, -75, 0.30, 15),
    "side-left": (0.70, 90, 0.15, 12),
    "side-right": (0.70, -90, 0.15, 12),
    "back": (0.90, 180, 0.30, 20),
}


@pytest.mark.parametrize("table", [
    pytest.param(default_kick_table(), id="default_kick_table"),
    pytest.param(load_model(KickTable, KICK_TABLES / "aibo_ers7.yaml"), id="aibo_ers7.yaml"),
])
def test_kick_table_only_forward_is_measured(table: KickTable) -> None:
    status = {k.name: k.status for k in table.kicks}
    assert status["forward"] == "measured"
    others = {name: s for name, s in status.items() if name != "forward"}
    assert others, "the table has more kicks than forward"
    assert all(s == "illustrative" for s in others.values()), others


def test_default_kick_table_matches_spec_table() -> None:
    table = default_kick_table()
    assert table.names() == list(SPEC_KICKS)
    for k in table.kicks:
        assert (k.mu_r, k.mu_theta_deg, k.sigma_r, k.sigma_theta_deg) == SPEC_KICKS[k.name]
    assert table.mu_max == 2.20
    assert table.mean_sigma_theta == pytest.approx(
        math.radians(sum(v[3] for v in SPEC_KICKS.values()) / len(SPEC_KICKS)))


def test_shipped_kick_table_says_which_rows_are_illustrative() -> None:
    text = (KICK_TABLES / "aibo_ers7.yaml").read_text(encoding="utf-8")
    assert "illustrative" in text and "measured" in text


# --------------------------------------------------------------------- paper constants

def test_model_defaults_are_the_papers_constants() -> None:
    p = ModelParams()
    assert p.nu1_hz == 0.3  # ν1, eq. 13
    assert p.nu2_hz == 0.12  # ν2, eq. 21
    assert p.tau_s == 0.3  # τ, eq. 16
    assert p.hold_time_s == 3.0  # T_hold
    assert (p.grid_radii, p.grid_headings) == (24, 48)
    assert p.block_radius_m == 0.15
    assert (p.avoid_step_deg, p.avoid_max_deg) == (5.0, 90.0)
    assert p.filter == "gaussian"


def test_robot_defaults_are_the_papers_speeds() -> None:
    r = RobotConfig()
    assert r.speed_m_s == 0.4  # v_R
    assert r.turn_rate_deg_s == 120.0  # ω_R
    assert r.turn_rate_rad_s == pytest.approx(2 * math.pi / 3)


def test_field_and_referee_defaults_are_the_2006_league_rules() -> None:
    f = FieldConfig()
    assert (f.length_m, f.width_m, f.goal_width_m) == (5.40, 3.60, 0.80)
    assert (f.half_length, f.half_width, f.half_goal) == (2.70, 1.80, 0.40)
    ref = RefereeConfig()
    assert ref.hold_limit_s == ModelParams().hold_time_s == 3.0
    assert ref.out_shift_m == 1.0
