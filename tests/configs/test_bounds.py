"""Every number in every config is bounded and is a number: booleans are refused
(issue 9 item 8), physical values have upper limits (item 4), and the sizes of a
decision have caps (item 3). The limits are the table of docs/simulator.md."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pytest
from pydantic import BaseModel, ValidationError
from typer.testing import CliRunner

from gsscli.cli import app
from gsscli.configs.models import (
    Budget,
    FieldConfig,
    Kick,
    KickTable,
    ModelParams,
    NumbersOnly,
    RefereeConfig,
    RobotConfig,
    Strict,
    _numeric,
)
from gsscli.sim.config import BehaviourConfig, LogConfig, MatchConfig, PhysicsConfig
from gsscli.strategies.base import StrategyParams
from gsscli.strategies.gss import GSSParams
from gsscli.strategies.mc_priority import MCPriorityParams
from gsscli.tournament.config import Expect, MatchSettings, Pairing, TournamentConfig

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()

TEAMS = [{"name": "A", "strategy": "gss"}, {"name": "B", "strategy": "greedy"}]
KICK = {"name": "k", "mu_r": 1.0, "mu_theta_deg": 0, "sigma_r": 0.1, "sigma_theta_deg": 5}
# Each model with the least data it needs to be valid.
MODELS: list[tuple[type[BaseModel], dict[str, Any]]] = [
    (FieldConfig, {}), (RefereeConfig, {}), (RobotConfig, {}), (ModelParams, {}),
    (Kick, KICK), (Budget, {}), (PhysicsConfig, {}), (BehaviourConfig, {}), (LogConfig, {}),
    (MatchConfig, {"teams": TEAMS}), (MatchSettings, {}),
    (TournamentConfig, {"teams": TEAMS, "pairings": [["A", "B"]], "matches": 2}),
    (Pairing, {"teams": ["A", "B"]}), (Expect, {"min_win_rate": 0.5}),
    (GSSParams, {}), (MCPriorityParams, {}),
]


def _numeric_fields() -> list[tuple[type[BaseModel], dict[str, Any], str]]:
    return [(m, base, name) for m, base in MODELS for name, f in m.model_fields.items()
            if _numeric(f.annotation)]


NUMERIC = _numeric_fields()


def test_the_enumeration_finds_the_numbers() -> None:
    names = {f"{m.__name__}.{n}" for m, _, n in NUMERIC}
    assert {"RobotConfig.speed_m_s", "MatchConfig.halves", "TournamentConfig.matches",
            "Pairing.matches", "MCPriorityParams.n_dir", "Budget.max_steps"} <= names
    assert "RefereeConfig.goals" not in names  # a bool is not a number


@pytest.mark.parametrize(("model", "base", "name"), NUMERIC,
                         ids=[f"{m.__name__}.{n}" for m, _, n in NUMERIC])
def test_a_boolean_is_not_a_number(model: type[BaseModel], base: dict[str, Any],
                                   name: str) -> None:
    model.model_validate(base)  # the base is valid
    with pytest.raises(ValidationError) as info:
        model.model_validate({**base, name: True})
    err = info.value.errors()[0]
    assert err["loc"] == (name,) and err["msg"] == "expected a number, got a boolean"


@pytest.mark.parametrize(("model", "base", "name"), NUMERIC,
                         ids=[f"{m.__name__}.{n}" for m, _, n in NUMERIC])
def test_every_number_has_both_bounds(model: type[BaseModel], base: dict[str, Any],
                                      name: str) -> None:
    # A field added without limits fails here; None (Optional) counts as bounded.
    metadata = _all_metadata(model.model_fields[name])
    lower = any(getattr(m, k, None) is not None for m in metadata for k in ("gt", "ge"))
    upper = any(getattr(m, k, None) is not None for m in metadata for k in ("lt", "le"))
    assert lower and upper, f"{model.__name__}.{name} needs a lower and an upper bound"


def _all_metadata(field: Any) -> list[Any]:
    from typing import Annotated, get_args, get_origin

    found = list(field.metadata)
    stack = [field.annotation]
    while stack:
        ann = stack.pop()
        if get_origin(ann) is Annotated:
            args = get_args(ann)
            found += [m for a in args[1:] for m in getattr(a, "metadata", [a])]
            stack.append(args[0])
        else:
            stack += list(get_args(ann))
    return found


def test_booleans_are_refused_in_plug_in_parameters_and_lists() -> None:
    class PluginParams(StrategyParams):
        gain: float = 1.0
        count: int = 3

    class Points(Strict):
        xs: list[float]
        pair: tuple[float, float] | None = None

    with pytest.raises(ValidationError, match="expected a number, got a boolean"):
        PluginParams(gain=True)
    with pytest.raises(ValidationError, match="expected a number, got a boolean"):
        PluginParams(count=False)
    with pytest.raises(ValidationError, match="expected a number, got a boolean"):
        Points(xs=[1.0, True])
    with pytest.raises(ValidationError, match="expected a number, got a boolean"):
        Points(xs=[], pair=(1.0, False))
    assert PluginParams(gain=2, count=4).gain == 2.0 and Points(xs=[1, 2.5]).xs == [1.0, 2.5]
    assert issubclass(StrategyParams, NumbersOnly)


@pytest.mark.parametrize("word", ["true", "yes", "on", "false"])
def test_a_yaml_boolean_in_a_file_is_an_error_at_its_line(tmp_path: Path, word: str) -> None:
    path = tmp_path / "robot.yaml"
    path.write_text(f"radius_m: 0.12\nspeed_m_s: {word}\n", encoding="utf-8")
    result = runner.invoke(app, ["validate", str(path)])
    assert result.exit_code == 2, result.output
    assert f"{path}:2:" in result.stderr and "speed_m_s" in result.stderr
    assert "expected a number, got a boolean" in result.stderr


def test_numbers_as_strings_and_ints_are_still_numbers() -> None:
    # PyYAML reads 1e-3 (no dot) as a string; it must stay a valid float.
    assert MatchConfig.model_validate({"teams": TEAMS, "dt_s": "1e-3"}).dt_s == 0.001
    assert RobotConfig(speed_m_s=1).speed_m_s == 1.0


# --- physical limits -----------------------------------------------------------------

TOO_BIG = [
    (RobotConfig, {}, "speed_m_s", 10.0, 10.01),
    (RobotConfig, {}, "speed_m_s", 10.0, 1e20),
    (RobotConfig, {}, "speed_m_s", 10.0, 1e308),
    (RobotConfig, {}, "turn_rate_deg_s", 720.0, 721.0),
    (RobotConfig, {}, "radius_m", 2.0, 2.5),
    (FieldConfig, {}, "length_m", 120.0, 121.0),
    (FieldConfig, {"goal_width_m": 0.8}, "width_m", 90.0, 91.0),
    (FieldConfig, {}, "ball_radius_m", 0.5, 0.6),
    (Kick, KICK, "mu_r", 120.0, 121.0),
    (Kick, KICK, "sigma_r", 120.0, 1e300),
    (PhysicsConfig, {}, "take_speed_m_s", 50.0, 51.0),
    (PhysicsConfig, {}, "ball_deceleration_m_s2", 100.0, 101.0),
    (ModelParams, {}, "nu1_hz", 100.0, 101.0),
    (ModelParams, {}, "tau_s", 3600.0, 3601.0),
    (ModelParams, {}, "block_radius_m", 5.0, 6.0),
    (RefereeConfig, {}, "hold_limit_s", 3600.0, 1e9),
    (BehaviourConfig, {}, "support_ahead_m", 120.0, 1e9),
    (MatchConfig, {"teams": TEAMS}, "half_length_s", 36_000.0, 36_001.0),
]


@pytest.mark.parametrize(("model", "base", "name", "limit", "value"), TOO_BIG,
                         ids=[f"{m.__name__}.{n}={v:g}" for m, _, n, _, v in TOO_BIG])
def test_physical_values_have_upper_limits(model: type[BaseModel], base: dict[str, Any],
                                           name: str, limit: float, value: float) -> None:
    assert getattr(model.model_validate({**base, name: limit}), name) == limit
    with pytest.raises(ValidationError) as info:
        model.model_validate({**base, name: value})
    assert info.value.errors()[0]["loc"] == (name,)


TOO_SMALL = [
    (RobotConfig, {}, "speed_m_s", 0.01, 5e-324),
    (RobotConfig, {}, "turn_rate_deg_s", 1.0, 1e-300),
    (ModelParams, {}, "avoid_step_deg", 0.5, 5e-324),
    (Kick, KICK, "sigma_theta_deg", 0.1, 5e-324),
    (MatchConfig, {"teams": TEAMS}, "dt_s", 1e-4, 1e-6),
]


@pytest.mark.parametrize(("model", "base", "name", "limit", "value"), TOO_SMALL,
                         ids=[f"{m.__name__}.{n}={v:g}" for m, _, n, _, v in TOO_SMALL])
def test_tiny_values_that_would_overflow_are_refused(model: type[BaseModel],
                                                     base: dict[str, Any], name: str,
                                                     limit: float, value: float) -> None:
    model.model_validate({**base, name: limit})
    with pytest.raises(ValidationError):
        model.model_validate({**base, name: value})


def test_a_half_is_at_least_one_time_step() -> None:
    with pytest.raises(ValidationError, match="shorter than one time step"):
        MatchConfig.model_validate({"teams": TEAMS, "half_length_s": 0.01, "dt_s": 0.05})
    MatchConfig.model_validate({"teams": TEAMS, "half_length_s": 0.05, "dt_s": 0.05})


def test_decision_sizes_are_capped() -> None:
    ModelParams(grid_radii=400, grid_headings=500)  # 200,000 points: the cap
    with pytest.raises(ValidationError, match="too large"):
        ModelParams(grid_radii=401, grid_headings=500)
    ModelParams(grid_radii=100, grid_headings=200, filter="montecarlo", mc_samples=100)
    with pytest.raises(ValidationError, match="2,000,000"):
        ModelParams(grid_radii=100, grid_headings=200, filter="montecarlo", mc_samples=101)
    with pytest.raises(ValidationError):
        KickTable(name="t", kicks=[{**KICK, "name": f"k{i}"} for i in range(65)])
    with pytest.raises(ValidationError):
        MCPriorityParams(n_samples=4097)


# --- through the CLI: the reproductions of the issue ---------------------------------

SITUATION = """\
ball: {x: 1.10, y: -0.40}
own:
  - {x: 1.00, y: -0.40, theta_deg: 0}
opponents:
  - {x: 2.50, y: 0.00, theta_deg: 180}
holder: 0
"""


@pytest.mark.parametrize("command", ["decide", "score"])
@pytest.mark.parametrize("speed", ["1e308", "1.0e+20", "true"])
def test_an_absurd_robot_speed_is_refused_cleanly(tmp_path: Path, command: str,
                                                  speed: str) -> None:
    path = tmp_path / "s.yaml"
    path.write_text(SITUATION + f"robot: {{speed_m_s: {speed}}}\n", encoding="utf-8")
    result = runner.invoke(app, [command, str(path), "--json"])
    assert result.exit_code == 2, result.output
    assert result.stdout == "" and "Traceback" not in result.output
    assert "speed_m_s" in result.stderr and f"{path}:7:" in result.stderr


def test_the_limits_are_documented() -> None:
    doc = (ROOT / "docs" / "simulator.md").read_text(encoding="utf-8")
    for text in ("## Limits on physical values", "0.01–10 m/s", "1–720 °/s", "## Budget"):
        assert text in doc
    assert math.isclose(RobotConfig.model_fields["turn_rate_deg_s"].metadata[-1].le, 720.0)
