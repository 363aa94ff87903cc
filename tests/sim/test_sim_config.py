"""Match configs: the shipped example, sub-config files, and user errors with file,
line and field."""

from __future__ import annotations

from pathlib import Path

import pytest

from gsscli.configs.models import default_kick_table
from gsscli.errors import ConfigError
from gsscli.sim.config import MatchConfig, load_match_config
from gsscli.strategies.gss import GSSParams

ROOT = Path(__file__).resolve().parents[2]

BASE = """\
teams:
  - name: GSS
    strategy: gss
  - name: Greedy
    strategy: {strategy: greedy}
half_length_s: 30
"""


def write(tmp_path: Path, text: str, name: str = "m.yaml") -> Path:
    p = tmp_path / name
    p.write_text(text)
    return p


def test_shipped_config_is_a_full_match_of_gss_against_greedy():
    cfg = load_match_config(ROOT / "configs" / "match.yaml")
    assert [t.name for t in cfg.teams] == ["GSS", "Greedy"]
    assert [t.strategy.name for t in cfg.teams] == ["gss", "greedy"]
    assert (cfg.half_length_s, cfg.halves, cfg.duration_s) == (600.0, 2, 1200.0)
    assert cfg.teams[0].kicks == default_kick_table()
    assert isinstance(cfg.teams[0].strategy.build_params(), GSSParams)


def test_defaults_and_the_strategy_shorthand(tmp_path):
    cfg = load_match_config(write(tmp_path, BASE))
    assert cfg.teams[0].strategy.name == "gss" and cfg.teams[0].strategy.params_dict() == {
        "shoot_margin": 0.0}
    assert cfg.dt_s == 0.05 and cfg.halves == 2 and not cfg.swap_ends
    assert cfg.teams[1].robot.speed_m_s == 0.40


def test_sub_configs_are_loaded_relative_to_the_config_file(tmp_path):
    sub = tmp_path / "tables"
    sub.mkdir()
    (sub / "k.yaml").write_text(
        "name: two\nkicks:\n"
        "  - {name: a, mu_r: 1.0, mu_theta_deg: 0, sigma_r: 0.1, sigma_theta_deg: 5}\n"
        "  - {name: b, mu_r: 0.5, mu_theta_deg: 90, sigma_r: 0.1, sigma_theta_deg: 5}\n")
    (tmp_path / "robot.yaml").write_text("speed_m_s: 0.3\n")
    (tmp_path / "ref.yaml").write_text("holding: false\n")
    text = BASE.replace("    strategy: gss\n", "    strategy: gss\n    kicks: tables/k.yaml\n"
                        "    robot: robot.yaml\n") + "referee: ref.yaml\n"
    elsewhere = tmp_path / "run"
    elsewhere.mkdir()
    cfg = load_match_config(write(tmp_path, text))
    assert cfg.teams[0].kicks.names() == ["a", "b"]
    assert cfg.teams[1].kicks == default_kick_table()
    assert cfg.teams[0].robot.speed_m_s == 0.3
    assert cfg.referee.holding is False


@pytest.mark.parametrize(("edit", "words"), [
    (lambda t: t.replace("strategy: gss", "strategy: gs"), ["teams[0].strategy", "unknown"]),
    (lambda t: t + "halves: 0\n", ["halves", "greater than or equal to 1"]),
    (lambda t: t + "dt_seconds: 0.1\n", ["dt_seconds", "unknown key"]),
    (lambda t: t.replace("Greedy", "GSS"), ["different names"]),
    (lambda t: t.replace("strategy: gss", "strategy: {strategy: gss, shoot: 1}"),
     ["teams[0].strategy.shoot", "unknown key"]),
    (lambda t: t.replace("strategy: gss", "strategy: {name: gss, params: {shoot_margin: -1}}"),
     ["teams[0].strategy.params.shoot_margin"]),
    (lambda t: t.replace("strategy: gss", "strategy: gss\n    kicks: nope.yaml"),
     ["teams[0].kicks", "no such file", "nope.yaml"]),
    (lambda t: t + "model: missing/model.yaml\n", ["model", "no such file"]),
    (lambda t: t + "physics: {ball_deceleration_m_s2: .nan}\n", ["ball_deceleration_m_s2"]),
])
def test_user_errors_name_the_file_the_line_and_the_field(tmp_path, edit, words):
    path = write(tmp_path, edit(BASE))
    with pytest.raises(ConfigError) as info:
        load_match_config(path)
    text = "\n".join(info.value.lines)
    assert str(path) in text and all(w in text for w in words), text
    assert f"{path}:" in text.splitlines()[0]  # file:line:col first


def test_an_error_inside_a_referenced_file_names_that_file(tmp_path):
    (tmp_path / "robot.yaml").write_text("speed_m_s: -1\n")
    path = write(tmp_path, BASE.replace("    strategy: gss\n",
                                        "    strategy: gss\n    robot: robot.yaml\n"))
    with pytest.raises(ConfigError) as info:
        load_match_config(path)
    # The referencing file, line and key first, then the referenced file's own lines.
    head, inner = info.value.lines
    assert head.startswith(f"{path}:4:12: teams[0].robot: in the referenced file 'robot.yaml'")
    assert "robot.yaml:1" in inner and "speed_m_s" in inner


def test_configs_can_be_built_in_code_and_strings_are_paths():
    cfg = MatchConfig.model_validate(
        {"teams": [{"name": "a", "strategy": "random"}, {"name": "b", "strategy": "gss"}],
         "model": "model.yaml"},
        context={"base_dir": str(ROOT / "configs")})
    assert cfg.model.nu1_hz == pytest.approx(0.3)
