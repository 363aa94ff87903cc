"""One mechanism for "a path or an inline mapping" (``Ref[Model]``), one field-path
formatter and one top-level-mapping check, shared by situation, match and tournament
configs."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest
from pydantic import ValidationError

from gsscli.configs.kinds import validate_file
from gsscli.configs.located import field_path, require_mapping
from gsscli.configs.situation import read_situation
from gsscli.errors import ConfigError
from gsscli.sim.config import MatchConfig, load_match_config
from gsscli.tournament.config import load_tournament_config

ROOT = Path(__file__).resolve().parents[2]

SITUATION = """\
ball: {x: 0.5, y: 0.0}
own:
  - {x: 0.4, y: 0.0}
opponents:
  - {x: 2.0, y: 0.5}
holder: 0
robot: sub/robot.yaml
"""
MATCH = """\
teams:
  - name: A
    strategy: gss
    robot: sub/robot.yaml
  - {name: B, strategy: greedy}
"""
TOURNAMENT = """\
teams:
  - {name: A, strategy: gss, robot: sub/robot.yaml}
  - {name: B, strategy: greedy}
pairings: [[A, B]]
matches: 2
"""
# kind -> (text, loader, where the reference is: line:col, the key it is at)
CASES: dict[str, tuple[str, Callable[[Path], Any], str, str]] = {
    "situation": (SITUATION, read_situation, "7:8", "robot"),
    "match": (MATCH, load_match_config, "4:12", "teams[0].robot"),
    "tournament": (TOURNAMENT, load_tournament_config, "2:37", "teams[0].robot"),
}


def write(folder: Path, text: str, name: str = "config.yaml") -> Path:
    path = folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


def error_lines(load: Callable[[Path], Any], path: Path) -> list[str]:
    with pytest.raises(ConfigError) as info:
        load(path)
    return info.value.lines


@pytest.mark.parametrize("kind", CASES)
def test_a_referenced_file_loads_the_same_way_everywhere(tmp_path: Path, kind: str) -> None:
    text, load, _, _ = CASES[kind]
    write(tmp_path, "speed_m_s: 0.25\n", "sub/robot.yaml")
    loaded = load(write(tmp_path, text))
    robot = loaded.robot if kind == "situation" else loaded.teams[0].robot
    assert robot.speed_m_s == 0.25


@pytest.mark.parametrize("kind", CASES)
def test_an_error_in_a_referenced_file_names_the_key_then_the_file(
        tmp_path: Path, kind: str) -> None:
    text, load, pos, key = CASES[kind]
    robot = write(tmp_path, "radius_m: 0.1\nspeed_m_s: -1\n", "sub/robot.yaml")
    path = write(tmp_path, text)
    assert error_lines(load, path) == [
        f"{path}:{pos}: {key}: in the referenced file 'sub/robot.yaml':",
        f"{robot}:2:12: speed_m_s: Input should be greater than or equal to 0.01 (got -1)",
    ]


@pytest.mark.parametrize("kind", CASES)
def test_a_missing_referenced_file_is_named_at_its_key(tmp_path: Path, kind: str) -> None:
    text, load, pos, key = CASES[kind]
    path = write(tmp_path, text)
    assert error_lines(load, path) == [
        f"{path}:{pos}: {key}: no such file 'sub/robot.yaml':",
        f"{tmp_path / 'sub' / 'robot.yaml'}: no such file",
    ]


@pytest.mark.parametrize("kind", CASES)
def test_an_empty_path_is_an_error_at_its_key(tmp_path: Path, kind: str) -> None:
    text, load, pos, key = CASES[kind]
    path = write(tmp_path, text.replace("sub/robot.yaml", "' '"))
    (line,) = error_lines(load, path)
    assert line.startswith(f"{path}:{pos}: {key}: empty path; give a file name")


def test_paths_in_a_referenced_file_are_relative_to_it_and_errors_nest(tmp_path: Path) -> None:
    write(tmp_path, "speed_m_s: 0.3\n", "sub/robot.yaml")
    write(tmp_path, "name: C\nstrategy: greedy\nrobot: ../robots/r.yaml\n", "teams/c.yaml")
    write(tmp_path, "radius_m: -0.1\n", "robots/r.yaml")
    robot = tmp_path / "teams" / ".." / "robots" / "r.yaml"  # as named, next to c.yaml
    path = write(tmp_path, TOURNAMENT.replace("  - {name: B, strategy: greedy}\n",
                                              "  - {name: B, strategy: greedy}\n"
                                              "  - teams/c.yaml\n"))
    lines = error_lines(load_tournament_config, path)
    assert lines == [
        f"{path}:4:5: teams[2]: in the referenced file 'teams/c.yaml':",
        f"{tmp_path / 'teams' / 'c.yaml'}:3:8: robot: in the referenced file "
        "'../robots/r.yaml':",
        f"{robot}:1:11: radius_m: Input should be greater than 0 (got -0.1)",
    ]


def test_in_code_a_bad_referenced_file_is_a_validation_error_naming_it(tmp_path: Path) -> None:
    write(tmp_path, "nu1_hz: -1\n", "model.yaml")
    data = {"teams": [{"name": "a", "strategy": "gss"}, {"name": "b", "strategy": "gss"}],
            "model": "model.yaml"}
    with pytest.raises(ValidationError) as info:
        MatchConfig.model_validate(data, context={"base_dir": str(tmp_path)})
    assert "model.yaml:1:9: nu1_hz" in str(info.value)


def test_the_field_path_formatter() -> None:
    assert field_path(("teams", 1, "kicks")) == "teams[1].kicks"
    assert field_path(()) == ""
    assert field_path((0, "x")) == "[0].x"
    assert len(field_path(("k" * 10_000,))) == 60  # a key echoed in a message is bounded


@pytest.mark.parametrize("load", [read_situation, load_match_config, load_tournament_config,
                                  validate_file])
def test_every_kind_refuses_a_top_level_list_alike(tmp_path: Path, load: Any) -> None:
    path = write(tmp_path, "- 1\n- 2\n")
    assert error_lines(load, path) == [
        f"{path}:1:1: expected a mapping of keys at the top level, got a list"]


def test_require_mapping_without_a_file() -> None:
    assert require_mapping({"a": 1}, None, None) == {"a": 1}
    with pytest.raises(ConfigError) as info:
        require_mapping("text", None, None)
    assert info.value.lines == ["expected a mapping of keys at the top level, got a string"]


@pytest.mark.parametrize("phrase", ["expected a mapping of keys at the top",
                                    "if isinstance(p, int) else f\".{p}\"",
                                    "def dotted(", "def _where(", "def _maybe_file(",
                                    "def _resolve("])
def test_one_implementation_of_each(phrase: str) -> None:
    # The formatter, the top-level check and the reference loader live in one place.
    hits = [p for p in (ROOT / "gsscli").rglob("*.py") if phrase in p.read_text("utf-8")]
    expected = [ROOT / "gsscli" / "configs" / "located.py"] \
        if phrase.startswith("expected") else []
    assert hits == expected, hits
