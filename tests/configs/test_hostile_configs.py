"""Hostile or careless config files (issue 9, item 8): each ends in exit code 2 (or a
warning) with a bounded message naming the file:line:col of the key, no traceback
and no hang."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner, Result

from gsscli.cli import app
from gsscli.configs.situation import read_situation

ROOT = Path(__file__).resolve().parents[2]
runner = CliRunner()
BIG = "x" * 1_500_000  # a 1.5 MB scalar: the reader's 2 MB limit lets it through
MAX_ERROR_CHARS = 2_000

SITUATION = """\
ball: {x: 1.10, y: -0.40}
own:
  - {x: 1.00, y: -0.40, theta_deg: 0}
  - {x: -1.00, y: 0.50}
opponents:
  - {x: 2.40, y: 0.00, theta_deg: 180}
holder: 0
held_s: 0.5
"""
MATCH = """\
teams:
  - {name: A, strategy: gss}
  - {name: B, strategy: greedy}
half_length_s: 10
"""
TOURNAMENT = """\
teams:
  - {name: A, strategy: gss}
  - {name: B, strategy: greedy}
pairings:
  - [A, B]
matches: 2
"""


def write(folder: Path, text: str, name: str = "config.yaml") -> Path:
    path = folder / name
    path.write_text(text, encoding="utf-8")
    return path


def invoke(*args: str | Path) -> Result:
    return runner.invoke(app, [str(a) for a in args])


def refused(*args: str | Path) -> str:
    """The stderr of a command that must fail as a user error, cleanly and briefly."""
    result = invoke(*args)
    assert result.exit_code == 2, result.output[:MAX_ERROR_CHARS]
    assert "Traceback" not in result.output
    assert len(result.stderr) < MAX_ERROR_CHARS, len(result.stderr)
    return result.stderr


# ------------------------------------------------------------- a 1.5 MB bad scalar

@pytest.mark.parametrize(("text", "where"), [
    (SITUATION.replace("held_s: 0.5", f"held_s: '{BIG}'"), ":8:9: held_s: "),
    (SITUATION.replace("held_s: 0.5", f"held_s: !!float {BIG}"), ":8:9: "),
    (SITUATION + f"{BIG}: 1\n", ":9:"),  # a key YAML cannot even scan
    (SITUATION + f"kicks: {BIG}\n", ":9:8: kicks: "),
    (SITUATION + f"field: {{length_m: 5.4}}\nfield: {BIG}\n", ":10:1: "),
    (MATCH.replace("strategy: gss", f"strategy: {BIG}"), ":2:25: teams[0].strategy: "),
    (MATCH.replace("name: A", f"name: {BIG}"), ":2:12: teams[0].name: "),
    (TOURNAMENT.replace("[A, B]", f"[A, {BIG}]"), ":5:9: pairings[0].teams[1]: "),
])
def test_a_huge_bad_value_is_not_echoed_whole(tmp_path: Path, text: str, where: str) -> None:
    path = write(tmp_path, text)
    err = refused("validate", path)
    assert f"{path}{where}" in err, err


# ---------------------------------------------- cross-field errors point at their key

@pytest.mark.parametrize(("text", "name", "where", "words"), [
    ("width_m: 3.6\ngoal_width_m: 4.0\n", "field.yaml", ":2:15: goal_width_m: ",
     "must be smaller than width_m"),
    (SITUATION + "field: {goal_width_m: 4.0}\n", "situation.yaml",
     ":9:23: field.goal_width_m: ", "must be smaller than width_m"),
    (MATCH.replace("name: B", "name: A"), "match.yaml", ":3:12: teams[1].name: ",
     "different names"),
    (TOURNAMENT.replace("[A, B]\n", "[A, B]\n  - [B, A]\n"), "t.yaml", ":6:5: pairings[1].teams: ",
     "paired twice"),
    (TOURNAMENT.replace("name: B", "name: A"), "t.yaml", ":3:12: teams[1].name: ",
     "two teams are named 'A'"),
    (TOURNAMENT.replace("[A, B]", "[A, C]"), "t.yaml", ":5:9: pairings[0].teams[1]: ",
     "no team named 'C'"),
])
def test_a_whole_document_rule_points_at_the_key(tmp_path: Path, text: str, name: str,
                                                  where: str, words: str) -> None:
    path = write(tmp_path, text, name)
    (line,) = refused("validate", path).splitlines()
    assert line.startswith(f"error: {path}{where}") and words in line, line
    assert "{" not in line  # the document is not dumped


# ------------------------------------------------------------------ not regular files

def test_a_device_is_not_called_missing(tmp_path: Path) -> None:
    path = write(tmp_path, SITUATION + "field: /dev/zero\n")
    err = refused("score", path)
    assert f"{path}:9:8: field: in the referenced file '/dev/zero':" in err
    assert "/dev/zero: is a character device, not a regular file" in err
    assert "no such file" not in err
    assert "is a character device" in refused("validate", "/dev/null")


def test_a_directory_is_refused(tmp_path: Path) -> None:
    (tmp_path / "sub").mkdir()
    path = write(tmp_path, MATCH + "field: sub\n")
    assert f"{tmp_path / 'sub'}: is a directory, not a file" in refused("validate", path)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="no FIFOs here")
@pytest.mark.parametrize("referenced", [False, True])
def test_a_fifo_is_refused_without_blocking(tmp_path: Path, referenced: bool) -> None:
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    target = write(tmp_path, MATCH + f"field: {fifo}\n") if referenced else fifo
    # Nobody ever writes to the pipe: opening it for reading would block for good.
    proc = subprocess.run([sys.executable, "-m", "gsscli", "validate", str(target)],
                          capture_output=True, text=True, timeout=120,
                          env={**os.environ, "PYTHONPATH": str(ROOT)})
    assert proc.returncode == 2, proc.stderr
    assert f"{fifo}: is a named pipe (FIFO), not a regular file" in proc.stderr
    assert "Traceback" not in proc.stderr


# ---------------------------------------------------------------------- a log header

def test_a_bad_log_header_is_a_clear_log_format_error(tmp_path: Path) -> None:
    log = write(tmp_path, '{"type":"header","version":1,"teams":["ab","cd"],'
                          '"robot_radius_m":[0.1]}\n{"type":"end","t":0,"score":[0,0]}\n',
                "match.jsonl")
    err = refused("replay", log, "-o", tmp_path / "r.html")
    assert f"{log}:1: header: 'teams' must be two objects with a 'name' and a 'strategy'" in err
    assert "dictionary update" not in err


# -------------------------------------------------------------- doubtful situations

def test_a_holder_far_from_the_ball_is_a_warning(tmp_path: Path) -> None:
    path = write(tmp_path, SITUATION.replace("ball: {x: 1.10", "ball: {x: -1.70"))
    result = invoke("score", path, "--json")
    assert result.exit_code == 0, result.output
    (line,) = result.stderr.splitlines()
    assert line.startswith(f"warning: {path}:7:9: holder: the holder own[0] is 2.7 m")
    assert read_situation(path).warnings == (line.removeprefix("warning: "),)
    assert invoke("validate", path).stderr == result.stderr


def test_a_holder_at_the_ball_and_a_ball_in_a_goal_give_no_warning(tmp_path: Path) -> None:
    assert read_situation(write(tmp_path, SITUATION)).warnings == ()
    in_goal = write(tmp_path, SITUATION.replace("{x: 1.10, y: -0.40}", "{x: 2.80, y: 0.10}"),
                    "g.yaml")
    assert read_situation(in_goal).warnings == ()


def test_overlapping_robots_are_a_warning(tmp_path: Path) -> None:
    path = write(tmp_path, SITUATION.replace("{x: 2.40, y: 0.00", "{x: -1.10, y: 0.45"))
    (warning,) = read_situation(path).warnings
    assert warning.startswith(f"{path}:6:5: opponents[0]: this robot overlaps own[1]")


def test_two_robots_on_one_spot_are_refused(tmp_path: Path) -> None:
    path = write(tmp_path, SITUATION.replace("{x: 2.40, y: 0.00", "{x: -1.00, y: 0.50"))
    (line,) = refused("score", path).splitlines()
    assert line.startswith(f"error: {path}:6:5: opponents[0]: this robot is on the same "
                           "spot as own[1]")


def test_the_ball_inside_a_robot_is_refused(tmp_path: Path) -> None:
    path = write(tmp_path, SITUATION.replace("{x: 2.40, y: 0.00", "{x: 1.12, y: -0.42"))
    (line,) = refused("decide", path).splitlines()
    assert line.startswith(f"error: {path}:1:7: ball: the ball is inside opponents[0]")
