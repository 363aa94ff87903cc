"""`gss score`, `gss decide`, `gss validate` through the CLI: the JSON output contract
(``spec/gss.md``) on the shipped situations, and every way a user file can be wrong
ending in one or two ``error:`` lines naming the file and the field, exit code 2 and
no traceback."""

from __future__ import annotations

import json
import math
import random
import re
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner, Result

from gsscli import __version__, api
from gsscli.cli import app

ROOT = Path(__file__).resolve().parents[2]
SITUATIONS = sorted((ROOT / "configs" / "situations").glob("*.yaml"))
KICK_TABLE = ROOT / "kick_tables" / "aibo_ers7.yaml"

# In this typer (its vendored click), stdout and stderr are always captured apart:
# `result.stdout`, `result.stderr`, and `result.output` with both interleaved.
runner = CliRunner()

SCORE_KEYS = ("gss", "p_own", "p_opp", "p_catch", "t_catch", "t_catch_opp", "t_free",
              "t_free_opp", "t_align", "t_align_opp", "opening", "opening_opp",
              "own_after_own", "own_after_opp", "opp_after_opp", "opp_after_own")
ACTION_KEYS = frozenset({"target", "kick", "score", "filtered", "ideal", "dribble_time",
                         "displacement", "rotation", "out_of_field", "replaced", "goal"})
DECIDE_KEYS = ACTION_KEYS | {"gss_now", "alternatives"}

# A small valid situation; tests derive broken ones from it by replacing one piece.
BASE = """\
ball: {x: 1.10, y: -0.40}
own:
  - {x: 1.00, y: -0.40, theta_deg: 0}
  - {x: -2.50, y: 0.00, theta_deg: 0}
opponents:
  - {x: 1.60, y: -0.20, theta_deg: 180}
holder: 0
held_s: 0.0
"""


def invoke(*args: str | Path) -> Result:
    return runner.invoke(app, [str(a) for a in args])


def write(tmp_path: Path, text: str | bytes, name: str = "situation.yaml") -> Path:
    path = tmp_path / name
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text, encoding="utf-8")
    return path


def variant(old: str, new: str, base: str = BASE) -> str:
    assert old in base, f"{old!r} not in the base situation"
    return base.replace(old, new, 1)


def ok_json(*args: str | Path) -> dict[str, Any]:
    result = invoke(*args)
    assert result.exit_code == 0, result.output
    assert result.stderr == "", result.stderr
    out = json.loads(result.stdout)  # fails on a second object or any stray text
    assert isinstance(out, dict)
    return out


def user_error(*args: str | Path) -> str:
    """Run a command that must fail cleanly; return its error text (stderr)."""
    result = invoke(*args)
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert result.exception is None or isinstance(result.exception, SystemExit), (
        repr(result.exception))
    assert result.stdout == "", result.stdout
    lines = result.stderr.strip().splitlines()
    assert 1 <= len(lines) <= 2, result.stderr
    assert all(ln.startswith("error: ") for ln in lines), result.stderr
    return result.stderr


# --------------------------------------------------------------------------- score --json

@pytest.mark.parametrize("path", SITUATIONS, ids=lambda p: p.stem)
def test_score_json_has_every_contract_key_as_finite_float(path: Path) -> None:
    out = ok_json("score", path, "--json")
    missing = [k for k in SCORE_KEYS if k not in out]
    assert not missing, missing
    for k in SCORE_KEYS:
        assert type(out[k]) is float, (k, out[k])
        assert math.isfinite(out[k]), (k, out[k])
    assert out["gss"] == pytest.approx(out["p_own"] - out["p_opp"], abs=1e-12)
    assert -1.0 <= out["gss"] <= 1.0
    for k in ("p_own", "p_opp", "p_catch", "own_after_own", "own_after_opp",
              "opp_after_opp", "opp_after_own"):
        assert 0.0 <= out[k] <= 1.0, (k, out[k])


def test_score_ball_in_attacked_goal_is_one(tmp_path: Path) -> None:
    path = write(tmp_path, variant("ball: {x: 1.10, y: -0.40}", "ball: {x: 2.80, y: 0.10}"))
    out = ok_json("score", path, "--json")
    assert (out["gss"], out["p_own"], out["p_opp"]) == (1.0, 1.0, 0.0)


def test_score_ball_in_own_goal_is_minus_one(tmp_path: Path) -> None:
    path = write(tmp_path, variant("ball: {x: 1.10, y: -0.40}", "ball: {x: -2.80, y: -0.10}"))
    out = ok_json("score", path, "--json")
    assert (out["gss"], out["p_own"], out["p_opp"]) == (-1.0, 0.0, 1.0)


def test_score_without_json_prints_a_readable_breakdown() -> None:
    result = invoke("score", SITUATIONS[0])
    assert result.exit_code == 0, result.output
    assert "GSS" in result.stdout and "Breakdown" in result.stdout


# -------------------------------------------------------------------------- decide --json

def _check_action(a: dict[str, Any], keys: frozenset[str]) -> None:
    missing = keys - set(a)
    assert not missing, sorted(missing)
    assert len(a["target"]) == 2 and len(a["replaced"]) == 2 and len(a["displacement"]) == 2
    assert isinstance(a["out_of_field"], bool) and isinstance(a["goal"], bool)
    assert isinstance(a["kick"], str | None)
    for k in ("score", "ideal", "rotation"):
        assert type(a[k]) is float, (k, a[k])
    if not a["out_of_field"]:
        assert a["replaced"] == a["target"]


@pytest.mark.parametrize("path", SITUATIONS, ids=lambda p: p.stem)
def test_decide_json_has_every_contract_key(path: Path) -> None:
    out = ok_json("decide", path, "--json")
    _check_action(out, DECIDE_KEYS)
    assert isinstance(out["kick"], str) and out["kick"]
    assert -1.0 <= out["gss_now"] <= 1.0
    assert isinstance(out["alternatives"], list)
    for alt in out["alternatives"]:
        _check_action(alt, ACTION_KEYS)
        assert "gss_now" not in alt and "alternatives" not in alt


def test_decide_gss_now_equals_score_of_the_same_situation() -> None:
    path = SITUATIONS[0]
    assert ok_json("decide", path, "--json")["gss_now"] == pytest.approx(
        ok_json("score", path, "--json")["gss"], abs=1e-12)


@pytest.mark.parametrize("top", [0, 1, 5])
def test_decide_top_limits_the_alternatives(top: int) -> None:
    out = ok_json("decide", SITUATIONS[0], "--json", "--top", str(top))
    assert len(out["alternatives"]) == top  # the map has far more than 5 options
    # The CLI lists the decision map's own alternatives, in order.
    dm = api.decide(api.load_situation(SITUATIONS[0]))
    assert out["alternatives"] == json.loads(json.dumps(
        [api.action_dict(a) for a in dm.alternatives(top)]))
    if top:
        assert out["alternatives"][0]["score"] <= out["score"]
        text = invoke("decide", SITUATIONS[0], "--top", str(top)).stdout
        assert "Next best alternatives" in text
        for alt in out["alternatives"]:
            assert f"{alt['target'][0]:.2f}, {alt['target'][1]:.2f}" in text


def test_decide_top_out_of_range_is_a_usage_error() -> None:
    result = invoke("decide", SITUATIONS[0], "--top", "-1")
    assert result.exit_code == 2
    assert "Traceback" not in result.output


def test_decide_plot_writes_a_png(tmp_path: Path) -> None:
    out_png = tmp_path / "out.png"
    result = invoke("decide", SITUATIONS[0], "--json", "--top", "5", "--plot", out_png)
    assert result.exit_code == 0, result.output
    json.loads(result.stdout)  # --plot does not spoil the JSON
    data = out_png.read_bytes()
    assert len(data) > 1000
    assert data.startswith(b"\x89PNG\r\n\x1a\n")


def test_decide_without_json_explains_the_choice() -> None:
    result = invoke("decide", SITUATIONS[0])
    assert result.exit_code == 0, result.output
    assert "Choice" in result.stdout


# ------------------------------------------------------------------------ help, version

@pytest.mark.parametrize("command", ["score", "decide", "validate"])
@pytest.mark.parametrize("flag", ["--help", "-h"])
def test_help_works_and_shows_an_example(command: str, flag: str) -> None:
    result = invoke(command, flag)
    assert result.exit_code == 0, result.output
    assert "Usage" in result.stdout
    assert "Example" in result.stdout
    assert f"gss {command} " in result.stdout


def test_root_help_lists_the_core_commands() -> None:
    result = invoke("--help")
    assert result.exit_code == 0, result.output
    for command in ("score", "decide", "validate"):
        assert command in result.stdout


@pytest.mark.parametrize("flag", ["--version", "-V"])
def test_version_prints_the_package_version(flag: str) -> None:
    result = invoke(flag)
    assert result.exit_code == 0, result.output
    assert result.stdout.strip() == f"gsscli {__version__}"


# ------------------------------------------------------------------------- bad input

def test_malformed_yaml_names_file_line_and_column(tmp_path: Path) -> None:
    path = write(tmp_path, variant("  - {x: 1.00, y: -0.40, theta_deg: 0}\n",
                                   "  - {x: 1.00, y: -0.40, theta_deg: 0\n"))
    err = user_error("score", path)
    assert re.search(rf"{re.escape(str(path))}:\d+:\d+: malformed YAML", err), err
    assert ":4:" in err  # the parser notices at the next line


def test_wrong_type_names_the_field_and_the_value(tmp_path: Path) -> None:
    path = write(tmp_path, variant("theta_deg: 0}", "theta_deg: north}"))
    err = user_error("score", path)
    assert f"{path}:3:" in err
    assert "own[0].theta_deg" in err and "north" in err


def test_unknown_key_lists_the_allowed_keys(tmp_path: Path) -> None:
    path = write(tmp_path, BASE + "colour: red\n")
    err = user_error("score", path)
    assert f"{path}:9:1: colour: unknown key" in err
    assert "opponents" in err  # the allowed keys are listed


def test_misspelt_key_suggests_the_right_one(tmp_path: Path) -> None:
    path = write(tmp_path, variant("opponents:", "opponets:"))
    err = user_error("score", path)
    assert str(path) in err
    assert "opponets: unknown key, did you mean 'opponents'?" in err


def test_missing_file_is_named(tmp_path: Path) -> None:
    path = tmp_path / "nope.yaml"
    err = user_error("score", path)
    assert f"{path}: no such file" in err


def test_folder_instead_of_file_is_named(tmp_path: Path) -> None:
    err = user_error("decide", tmp_path)
    assert f"{tmp_path}: is a directory" in err


@pytest.mark.parametrize(("value", "shown"), [(".nan", "nan"), (".inf", "inf"),
                                              ("-.inf", "-inf"), (".NaN", "nan")])
def test_nan_and_inf_are_rejected(tmp_path: Path, value: str, shown: str) -> None:
    path = write(tmp_path, variant("ball: {x: 1.10,", f"ball: {{x: {value},"))
    err = user_error("score", path)
    assert f"{path}:1:" in err
    assert "ball.x" in err and "finite" in err and shown in err


def test_nan_in_a_robot_heading_is_rejected(tmp_path: Path) -> None:
    path = write(tmp_path, variant("theta_deg: 180}", "theta_deg: .nan}"))
    err = user_error("score", path)
    assert "opponents[0].theta_deg" in err and "finite" in err


def _kick_row(name: str = "a", mu_r: str = "1.0", sigma_r: str = "0.2") -> str:
    return (f"    - {{name: {name}, mu_r: {mu_r}, mu_theta_deg: 0, sigma_r: {sigma_r}, "
            "sigma_theta_deg: 10}\n")


def _inline_kicks(*rows: str) -> str:
    return BASE + "kicks:\n  name: test\n  kicks:\n" + "".join(rows)


@pytest.mark.parametrize(("row", "field"), [
    pytest.param(_kick_row(sigma_r="-0.1"), "kicks.kicks[0].sigma_r", id="negative-sigma_r"),
    pytest.param(_kick_row(sigma_r="0"), "kicks.kicks[0].sigma_r", id="zero-sigma_r"),
    pytest.param(_kick_row(mu_r="0"), "kicks.kicks[0].mu_r", id="zero-mu_r"),
    pytest.param(_kick_row(mu_r="-1"), "kicks.kicks[0].mu_r", id="negative-mu_r"),
])
def test_bad_inline_kick_value_names_the_field(tmp_path: Path, row: str, field: str) -> None:
    path = write(tmp_path, _inline_kicks(row))
    err = user_error("score", path)
    assert f"{path}:12:" in err
    assert field in err and "greater than 0" in err


def test_duplicate_kick_names_are_rejected(tmp_path: Path) -> None:
    path = write(tmp_path, _inline_kicks(_kick_row("a"), _kick_row("b"), _kick_row("a")))
    err = user_error("score", path)
    assert str(path) in err and "kicks.kicks" in err
    assert "duplicate kick name 'a'" in err


def test_empty_kick_table_is_rejected(tmp_path: Path) -> None:
    path = write(tmp_path, BASE + "kicks: {name: test, kicks: []}\n")
    err = user_error("score", path)
    assert f"{path}:9:" in err and "kicks.kicks" in err and "at least 1" in err


@pytest.mark.parametrize(("old", "new", "field", "where"), [
    pytest.param("- {x: -2.50,", "- {x: -9.50,", "own", ":4:", id="own-robot"),
    pytest.param("- {x: 1.60, y: -0.20", "- {x: 1.60, y: 2.50", "opponents", ":6:",
                 id="opponent"),
    pytest.param("ball: {x: 1.10, y: -0.40}", "ball: {x: 3.50, y: 0.00}", "ball", ":1:",
                 id="ball"),
])
def test_off_the_carpet_names_the_field_and_the_limits(tmp_path: Path, old: str, new: str,
                                                       field: str, where: str) -> None:
    path = write(tmp_path, variant(old, new))
    err = user_error("score", path)
    assert f"{path}{where}" in err
    assert f": {field}" in err and "off the carpet" in err and "allowed" in err


def test_off_the_carpet_robot_path_uses_the_same_index_style(tmp_path: Path) -> None:
    path = write(tmp_path, variant("- {x: -2.50,", "- {x: -9.50,"))
    err = user_error("score", path)
    assert "own[1]:" in err


def test_holder_that_does_not_exist_lists_the_allowed_indices(tmp_path: Path) -> None:
    path = write(tmp_path, variant("holder: 0", "holder: 5"))
    err = user_error("decide", path)
    assert f"{path}:7:" in err and "holder" in err and "0 to 1" in err


def test_negative_holder_is_rejected(tmp_path: Path) -> None:
    path = write(tmp_path, variant("holder: 0", "holder: -1"))
    err = user_error("decide", path)
    assert f"{path}:7:" in err and "holder" in err


def test_boolean_holder_is_rejected(tmp_path: Path) -> None:
    path = write(tmp_path, variant("holder: 0", "holder: true"))
    err = user_error("decide", path)
    assert "holder" in err


def test_decide_without_holder_says_how_to_add_one(tmp_path: Path) -> None:
    path = write(tmp_path, variant("holder: 0\n", ""))
    err = user_error("decide", path)
    assert str(path) in err and "holder" in err


def test_score_without_holder_is_fine(tmp_path: Path) -> None:
    path = write(tmp_path, variant("holder: 0\n", ""))
    ok_json("score", path, "--json")


@pytest.mark.parametrize(("team", "old"), [
    ("own", "own:\n  - {x: 1.00, y: -0.40, theta_deg: 0}\n  - {x: -2.50, y: 0.00, theta_deg: 0}\n"),
    ("opponents", "opponents:\n  - {x: 1.60, y: -0.20, theta_deg: 180}\n"),
])
def test_empty_team_is_rejected(tmp_path: Path, team: str, old: str) -> None:
    path = write(tmp_path, variant(old, f"{team}: []\n"))
    err = user_error("score", path)
    assert str(path) in err and f"{team}:" in err and "at least 1" in err


def test_held_longer_than_the_hold_limit_is_rejected(tmp_path: Path) -> None:
    path = write(tmp_path, variant("held_s: 0.0", "held_s: 4.0"))
    err = user_error("decide", path)
    assert f"{path}:8:" in err and "held_s" in err


def test_too_large_decision_grid_is_refused_before_allocating(tmp_path: Path) -> None:
    path = write(tmp_path, BASE + "model: {grid_radii: 100000, grid_headings: 100000}\n")
    err = user_error("decide", path)
    assert f"{path}:9:" in err and "model" in err and "grid_radii" in err
    assert "too large" in err


def test_inline_model_override_is_used(tmp_path: Path) -> None:
    path = write(tmp_path, BASE + "model: {grid_radii: 4, grid_headings: 8}\n")
    out = ok_json("decide", path, "--json")
    assert out["grid"]["radii"] == 4 and out["grid"]["headings"] == 8


# --------------------------------------------------------------------------- hostile YAML

def test_alias_bomb_is_refused(tmp_path: Path) -> None:
    lines = ['a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    for prev, name in zip("abcdefgh", "bcdefghi", strict=True):
        lines.append(f"{name}: &{name} [" + ", ".join([f"*{prev}"] * 9) + "]")
    path = write(tmp_path, "\n".join(lines) + "\n")
    err = user_error("score", path)
    assert re.search(rf"{re.escape(str(path))}:\d+:\d+: .*alias", err), err


@pytest.mark.parametrize("text", [
    pytest.param("ball: " + "[" * 10_000 + "\n", id="unclosed"),
    pytest.param("ball: " + "[" * 200 + "]" * 200 + "\n", id="closed"),
    pytest.param("ball:\n" + "".join("  " * i + "-\n" for i in range(1, 300)), id="block"),
])
def test_deeply_nested_yaml_is_refused(tmp_path: Path, text: str) -> None:
    path = write(tmp_path, text)
    err = user_error("score", path)
    assert re.search(rf"{re.escape(str(path))}:\d+:\d+: ", err), err
    assert "nest" in err


def test_binary_junk_is_refused(tmp_path: Path) -> None:
    rng = random.Random(20070701)
    junk = bytes(rng.randrange(256) for _ in range(4096)) + b"\0\0\0"
    path = write(tmp_path, junk)
    err = user_error("score", path)
    assert str(path) in err and "not a text YAML file" in err


def test_invalid_utf8_is_refused(tmp_path: Path) -> None:
    path = write(tmp_path, BASE.encode() + b"name: caf\xe9\n")
    err = user_error("score", path)
    assert str(path) in err and "UTF-8" in err


def test_python_object_tag_is_refused_and_not_run(tmp_path: Path) -> None:
    marker = tmp_path / "ran"
    path = write(tmp_path, variant(
        "holder: 0", f'holder: !!python/object/apply:os.system ["touch {marker}"]'))
    err = user_error("score", path)
    assert f"{path}:7:" in err and "unsupported YAML tag" in err
    assert not marker.exists()


@pytest.mark.parametrize("text", ["", "# only a comment\n", "- 1\n- 2\n", "just a string\n"])
def test_empty_or_non_mapping_file_is_refused(tmp_path: Path, text: str) -> None:
    path = write(tmp_path, text)
    err = user_error("score", path)
    assert str(path) in err


def test_two_yaml_documents_are_refused(tmp_path: Path) -> None:
    path = write(tmp_path, BASE + "---\n" + BASE)
    err = user_error("score", path)
    assert f"{path}:9:" in err and "second YAML document" in err


def test_duplicate_key_is_refused(tmp_path: Path) -> None:
    path = write(tmp_path, BASE + "holder: 1\n")
    err = user_error("score", path)
    assert f"{path}:9:" in err and "duplicate key 'holder'" in err


# --------------------------------------------------------------------- referenced files

def test_referenced_kick_table_relative_to_the_situation(tmp_path: Path) -> None:
    (tmp_path / "tables").mkdir()
    (tmp_path / "tables" / "k.yaml").write_text(
        "name: one\nkicks:\n" + _kick_row("only", mu_r="1.5").replace("    - ", "  - "),
        encoding="utf-8")
    sub = tmp_path / "sits"
    sub.mkdir()
    path = write(sub, BASE + "kicks: ../tables/k.yaml\n")
    out = ok_json("decide", path, "--json")
    assert out["kick"] == "only"


def test_shipped_kick_table_reference_works(tmp_path: Path) -> None:
    path = write(tmp_path, BASE + f"kicks: {KICK_TABLE}\n")
    ok_json("score", path, "--json")


def test_missing_referenced_file_is_named(tmp_path: Path) -> None:
    path = write(tmp_path, BASE + "kicks: missing.yaml\n")
    err = user_error("score", path)
    assert f"{tmp_path / 'missing.yaml'}: no such file" in err


def test_missing_referenced_file_names_the_situation_and_key(tmp_path: Path) -> None:
    path = write(tmp_path, BASE + "kicks: missing.yaml\n")
    err = user_error("score", path)
    assert f"{path}:9:" in err and "kicks" in err


def test_error_in_referenced_kick_table_names_that_file(tmp_path: Path) -> None:
    row = _kick_row(sigma_r="-1").replace("    - ", "  - ")
    table = write(tmp_path, "name: bad\nkicks:\n" + row, name="bad_table.yaml")
    path = write(tmp_path, BASE + "kicks: bad_table.yaml\n")
    err = user_error("score", path)
    assert f"{table}:3:" in err and "kicks[0].sigma_r" in err


def test_referenced_file_of_the_wrong_kind_is_named(tmp_path: Path) -> None:
    path = write(tmp_path, BASE + f"field: {ROOT / 'configs' / 'robot.yaml'}\n")
    result = invoke("score", path)
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert "robot.yaml" in result.stderr and "unknown key" in result.stderr


def test_inline_field_with_inconsistent_values_is_rejected(tmp_path: Path) -> None:
    path = write(tmp_path, BASE + "field: {goal_width_m: 4.0}\n")
    err = user_error("score", path)
    assert f"{path}:9:" in err and "goal_width_m" in err


# ------------------------------------------------------------------------- gss validate

def test_validate_reports_ok_and_errors_and_exits_2(tmp_path: Path) -> None:
    good = write(tmp_path, BASE, name="good.yaml")
    bad = write(tmp_path, variant("theta_deg: 0}", "theta_deg: north}"), name="bad.yaml")
    result = invoke("validate", good, bad, KICK_TABLE)
    assert result.exit_code == 2, result.output
    assert "Traceback" not in result.output
    assert f"OK  {good}  (situation)" in result.stdout
    assert f"OK  {KICK_TABLE}  (kicks)" in result.stdout
    assert str(bad) not in result.stdout
    errors = result.stderr.strip().splitlines()
    assert errors and all(ln.startswith(f"error: {bad}:") for ln in errors), errors
    assert "own[0].theta_deg" in result.stderr


def test_validate_all_good_exits_0() -> None:
    result = invoke("validate", *SITUATIONS, KICK_TABLE)
    assert result.exit_code == 0, result.output
    assert result.stdout.count("OK") == len(SITUATIONS) + 1


def test_validate_missing_file_and_unknown_kind(tmp_path: Path) -> None:
    result = invoke("validate", tmp_path / "nope.yaml")
    assert result.exit_code == 2 and "no such file" in result.stderr
    result = invoke("validate", KICK_TABLE, "--kind", "banana")
    assert result.exit_code == 2 and "unknown kind 'banana'" in result.stderr
    assert "Traceback" not in result.output


# ------------------------------------------------- the same checks through the Python API

def test_placement_error_without_a_file_has_no_empty_prefix() -> None:
    from gsscli.api import situation_from_data
    from gsscli.errors import ConfigError

    data = {"ball": {"x": 0.0, "y": 0.0}, "own": [{"x": 0.0, "y": 0.0}],
            "opponents": [{"x": 1.0, "y": 1.0}], "holder": 3}
    with pytest.raises(ConfigError) as info:
        situation_from_data(data)
    assert all(not ln.startswith(":") for ln in info.value.lines), info.value.lines


def test_a_file_of_another_kind_gets_a_hint_naming_its_kind() -> None:
    result = invoke("decide", ROOT / "configs" / "match.yaml")
    assert result.exit_code == 2
    assert "looks like a match config, not a situation config" in result.stderr
    assert "gss match" in result.stderr
    ok = invoke("decide", ROOT / "configs" / "situations" / "open_goal.yaml")
    assert "hint:" not in ok.stderr
