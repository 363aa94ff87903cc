"""Tests for gsscli.configs.reader: every way a user file can be wrong gives a ConfigError
naming the file, the place and the problem."""

from __future__ import annotations

import pickle
from pathlib import Path
from typing import Annotated, Any, Literal

import pytest
from pydantic import BaseModel, ConfigDict, Field, ValidationInfo, field_validator

from gsscli.configs.reader import NodeIndex, load_yaml
from gsscli.configs.validation import load_model, validate_model
from gsscli.errors import ConfigError


def write(tmp_path: Path, text: str | bytes, name: str = "situation.yaml") -> Path:
    path = tmp_path / name
    if isinstance(text, bytes):
        path.write_bytes(text)
    else:
        path.write_text(text, encoding="utf-8")
    return path


def load_error(path: Path, **kwargs: Any) -> ConfigError:
    with pytest.raises(ConfigError) as info:
        load_yaml(path, **kwargs)
    return info.value


# --------------------------------------------------------------------------- happy path

def test_load_returns_plain_data_and_positions(tmp_path: Path) -> None:
    path = write(tmp_path, "speed: 1.5\nown:\n  - name: a\n    theta_deg: 90\n"
                           "  - {name: b, theta_deg: -45.0}\n")
    data, index = load_yaml(path)
    assert data == {"speed": 1.5, "own": [{"name": "a", "theta_deg": 90},
                                          {"name": "b", "theta_deg": -45.0}]}
    assert isinstance(index, NodeIndex)
    assert index.locate(()) == (1, 1)
    assert index.locate(("speed",)) == (1, 8)
    assert index.locate(("own",)) == (3, 3)
    assert index.locate(("own", 0, "theta_deg")) == (4, 16)
    assert index.locate(("own", 1)) == (5, 5)
    assert index.locate(("own", 1, "name")) == (5, 12)
    assert index.locate_key(("own", 0, "theta_deg")) == (4, 5)
    assert index.locate(("own", 7)) is None
    assert index.nearest(("own", 1, "missing", 3)) == (5, 5)


def test_aliases_and_merges_are_copied_into_a_tree(tmp_path: Path) -> None:
    path = write(tmp_path, "base: &b {speed: 1, turn: 2}\nfast:\n  <<: *b\n  speed: 3\n"
                           "list: &l [1, 2]\nagain: *l\n")
    data, _ = load_yaml(path)
    assert data["fast"] == {"turn": 2, "speed": 3}  # explicit key beats the merged one
    data["again"].append(3)
    assert data["list"] == [1, 2]  # an alias is a copy, not a shared list


def test_bom_and_nesting_at_the_limit_are_accepted(tmp_path: Path) -> None:
    assert load_yaml(write(tmp_path, b"\xef\xbb\xbfa: 1\n"))[0] == {"a": 1}
    data, _ = load_yaml(write(tmp_path, "a: " + "[" * 63 + "]" * 63, "deep.yaml"))
    assert isinstance(data["a"], list)


def test_config_error_lines_str_and_pickle() -> None:
    err = ConfigError(["a.yaml:1:1: one", "a.yaml:2:1: two"], path="a.yaml")
    assert str(err) == "a.yaml:1:1: one\na.yaml:2:1: two"
    copy = pickle.loads(pickle.dumps(err))
    assert (copy.lines, copy.path) == (err.lines, "a.yaml")
    assert ConfigError("just one").lines == ["just one"]


# --------------------------------------------------------------------------- file errors

def test_missing_file(tmp_path: Path) -> None:
    err = load_error(tmp_path / "nope.yaml")
    assert "nope.yaml: no such file" in str(err)
    assert err.path == str(tmp_path / "nope.yaml")


def test_directory(tmp_path: Path) -> None:
    (tmp_path / "dir.yaml").mkdir()
    assert "dir.yaml: is a directory, not a file" in str(load_error(tmp_path / "dir.yaml"))


def test_unreadable_file(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    path = write(tmp_path, "a: 1\n")

    def deny(*args: Any, **kwargs: Any) -> Any:
        raise PermissionError(13, "Permission denied")

    # chmod 000 does not stop root (CI containers), so simulate the refusal.
    monkeypatch.setattr(Path, "open", deny)
    assert "situation.yaml: cannot read file (permission denied)" in str(load_error(path))


def test_file_too_large(tmp_path: Path) -> None:
    path = write(tmp_path, "a: " + "x" * 200 + "\n")
    err = load_error(path, max_bytes=100)
    assert "situation.yaml: file is too large" in str(err) and "100" in str(err)


@pytest.mark.parametrize(
    ("content", "detail"),
    [(b"a: 1\x00\x01\x02", "NUL bytes"), ("a: café\n".encode("latin-1"), "invalid UTF-8")],
)
def test_binary_junk(tmp_path: Path, content: bytes, detail: str) -> None:
    err = str(load_error(write(tmp_path, content)))
    assert "situation.yaml: not a text YAML file" in err and detail in err


def test_control_character(tmp_path: Path) -> None:
    err = str(load_error(write(tmp_path, "a: 1\nb: x\x01y\n")))
    assert "situation.yaml:2:5: not a text YAML file" in err


# --------------------------------------------------------------------------- YAML errors

def test_malformed_yaml_reports_line_and_column(tmp_path: Path) -> None:
    err = str(load_error(write(tmp_path, "speed: 1\n own: 2\n")))
    assert err.startswith(f"{tmp_path / 'situation.yaml'}:2:5: malformed YAML: ")
    assert "mapping values are not allowed" in err


def test_unclosed_flow_sequence_names_where_it_started(tmp_path: Path) -> None:
    err = str(load_error(write(tmp_path, "a: 1\nb: [1, 2\nc: 3\n")))
    assert "situation.yaml:3:2: malformed YAML" in err and "at line 2" in err


@pytest.mark.parametrize("text", ["", "# only a comment\n\n", "---\n"])
def test_empty_file(tmp_path: Path, text: str) -> None:
    assert "situation.yaml: file is empty" in str(load_error(write(tmp_path, text)))


def test_more_than_one_document(tmp_path: Path) -> None:
    err = str(load_error(write(tmp_path, "a: 1\n---\nb: 2\n")))
    assert "situation.yaml:2:1: a second YAML document starts here" in err


def test_billion_laughs_is_refused(tmp_path: Path) -> None:
    lines = ["lol1: &lol1 [lol, lol, lol, lol, lol, lol, lol, lol, lol]"]
    lines += [f"lol{i}: &lol{i} [" + ", ".join([f"*lol{i - 1}"] * 9) + "]" for i in range(2, 10)]
    path = write(tmp_path, "\n".join(lines) + "\n")
    # An unguarded loader would build 9**9 values and never return (or run out of
    # memory); the guard refuses it while composing.
    err = str(load_error(path))
    assert "situation.yaml:" in err and "aliases expand to more than" in err


def test_merge_key_bomb_is_refused(tmp_path: Path) -> None:
    lines = ["m1: &m1 {a: [x, x, x, x, x, x, x, x, x]}"]
    lines += [f"m{i}: &m{i} {{<<: *m{i - 1}, b: [" + ", ".join([f"*m{i - 1}"] * 9) + "]}"
              for i in range(2, 10)]
    assert "aliases expand" in str(load_error(write(tmp_path, "\n".join(lines) + "\n")))


def test_recursive_alias(tmp_path: Path) -> None:
    err = str(load_error(write(tmp_path, "a: &x [1, *x]\n")))
    assert "situation.yaml:1:4: an alias refers to a value that contains it" in err


def test_nesting_deeper_than_64_levels(tmp_path: Path) -> None:
    # The top-level mapping is level 1, so the 64th bracket (column 67) is level 65.
    err = str(load_error(write(tmp_path, "a: " + "[" * 100 + "]" * 100)))
    assert "situation.yaml:1:67: nested deeper than 64 levels" in err


def test_block_nesting_deeper_than_64_levels(tmp_path: Path) -> None:
    text = "".join("  " * i + f"k{i}:\n" for i in range(80)) + "  " * 80 + "v: 1\n"
    assert "nested deeper than 64 levels" in str(load_error(write(tmp_path, text)))


def test_pathological_nesting_is_a_config_error_not_recursion_error(tmp_path: Path) -> None:
    # libyaml stops this itself at depth 1000; either way the user sees one line.
    err = str(load_error(write(tmp_path, "[" * 10_000 + "]" * 10_000)))
    assert "situation.yaml:1:" in err and "nest" in err


@pytest.mark.parametrize(
    "text",
    ["a: !!python/object:os.system {}\n", "a: !!python/name:os.system ''\n",
     "a: !!python/object/apply:os.system ['echo hi']\n", "a: !!set {x, y}\n",
     "a: !!binary aGk=\n"],
)
def test_python_and_non_plain_tags_are_refused(tmp_path: Path, text: str) -> None:
    err = str(load_error(write(tmp_path, text)))
    assert "situation.yaml:1:4: unsupported YAML tag '!!" in err


def test_bad_explicit_scalar(tmp_path: Path) -> None:
    err = str(load_error(write(tmp_path, "a: !!int abc\n")))
    assert "situation.yaml:1:4: cannot read 'abc' as !!int" in err


@pytest.mark.parametrize(
    ("text", "expected"),
    [("1: a\n", ":1:1: key '1' is read as int"), ("yes: a\n", ":1:1: key 'yes' is read as bool"),
     ("b:\n  null: x\n", ":2:3: key 'null' is read as NoneType"),
     ("? [a, b]\n: c\n", ":1:3: mapping keys must be plain strings")],
)
def test_non_string_keys(tmp_path: Path, text: str, expected: str) -> None:
    assert f"situation.yaml{expected}" in str(load_error(write(tmp_path, text)))


def test_duplicate_key_names_both_lines(tmp_path: Path) -> None:
    err = str(load_error(write(tmp_path, "own:\n  - name: a\n    x: 1\n    name: b\n")))
    assert "situation.yaml:4:5: duplicate key 'name' (first defined at line 2)" in err


def test_undefined_alias(tmp_path: Path) -> None:
    err = str(load_error(write(tmp_path, "a: *nowhere\n")))
    assert "situation.yaml:1:4: malformed YAML" in err and "nowhere" in err


# --------------------------------------------------------------------------- validation

class Robot(BaseModel):
    model_config = ConfigDict(extra="forbid")
    name: str
    theta_deg: float = Field(allow_inf_nan=False)
    role: Literal["goalie", "striker"] = "striker"


class Greedy(BaseModel):
    model_config = ConfigDict(extra="forbid")
    type: Literal["greedy"]
    radius: float


class Passive(BaseModel):
    model_config = ConfigDict(extra="forbid")
    type: Literal["passive"]


class Situation(BaseModel):
    model_config = ConfigDict(extra="forbid")
    speed: float = Field(default=1.0, allow_inf_nan=False)
    own: list[Robot]
    strategy: Annotated[Greedy | Passive, Field(discriminator="type")] | None = None

    @field_validator("speed")
    @classmethod
    def _below_limit(cls, value: float, info: ValidationInfo) -> float:
        limit = (info.context or {}).get("max_speed", 10.0)
        if value > limit:
            raise ValueError(f"must be at most {limit}")
        return value


def model_error(tmp_path: Path, text: str, **kwargs: Any) -> list[str]:
    with pytest.raises(ConfigError) as info:
        load_model(Situation, write(tmp_path, text), **kwargs)
    return info.value.lines


def test_load_model_happy_path(tmp_path: Path) -> None:
    situation = load_model(Situation, write(tmp_path, "own:\n  - {name: a, theta_deg: 1}\n"))
    assert situation.own == [Robot(name="a", theta_deg=1.0)]


def test_wrong_type_has_file_line_column_field_and_input(tmp_path: Path) -> None:
    path = write(tmp_path, "own:\n  - name: a\n    theta_deg: 0\n  - name: b\n"
                           "    theta_deg: north\n")
    lines = model_error(tmp_path, path.read_text())
    assert lines == [f"{path}:5:16: own[1].theta_deg: Input should be a valid number, "
                     "unable to parse string as a number (got 'north')"]


def test_unknown_key_suggests_the_close_field(tmp_path: Path) -> None:
    lines = model_error(tmp_path, "own:\n  - name: a\n    theta_dge: 3\n")
    assert any(":3:5: own[0].theta_dge: unknown key, did you mean 'theta_deg'?" in line
               for line in lines)
    assert any(":2:5: own[0].theta_deg: Field required" in line for line in lines)


def test_unknown_top_level_key(tmp_path: Path) -> None:
    lines = model_error(tmp_path, "sped: 2\nown: []\n")
    assert lines == [f"{tmp_path / 'situation.yaml'}:1:1: sped: unknown key, "
                     "did you mean 'speed'?"]


def test_unknown_key_without_a_close_match_lists_allowed(tmp_path: Path) -> None:
    lines = model_error(tmp_path, "own:\n  - {name: a, theta_deg: 1, colour: red}\n")
    assert lines[0].endswith(":2:29: own[0].colour: unknown key; allowed: name, role, theta_deg")


def test_union_tag_is_not_shown_in_the_path(tmp_path: Path) -> None:
    lines = model_error(tmp_path, "own: []\nstrategy:\n  type: greedy\n  radios: 2\n")
    assert any(":4:3: strategy.radios: unknown key, did you mean 'radius'?" in line
               for line in lines)
    assert any(":3:3: strategy.radius: Field required" in line for line in lines)


def test_nan_is_rejected(tmp_path: Path) -> None:
    lines = model_error(tmp_path, "own:\n  - name: a\n    theta_deg: .nan\n")
    assert lines == [f"{tmp_path / 'situation.yaml'}:3:16: own[0].theta_deg: "
                     "Input should be a finite number (got nan)"]


def test_literal_error_names_allowed_values(tmp_path: Path) -> None:
    lines = model_error(tmp_path, "own:\n  - {name: a, theta_deg: 1, role: keeper}\n")
    assert "own[0].role: Input should be 'goalie' or 'striker' (got 'keeper')" in lines[0]


def test_validator_message_and_context(tmp_path: Path) -> None:
    lines = model_error(tmp_path, "speed: 3\nown: []\n", context={"max_speed": 2.0})
    assert lines == [f"{tmp_path / 'situation.yaml'}:1:8: speed: must be at most 2.0 (got 3)"]


def test_more_than_five_errors_are_truncated_in_file_order(tmp_path: Path) -> None:
    robots = "".join(f"  - {{name: r{i}, theta_deg: bad{i}}}\n" for i in range(8))
    lines = model_error(tmp_path, "own:\n" + robots + "speed: fast\n")
    assert len(lines) == 6
    assert [f":{i + 2}:" in line for i, line in enumerate(lines[:5])] == [True] * 5
    assert lines[-1] == "... and 4 more errors"


def test_long_input_is_truncated(tmp_path: Path) -> None:
    lines = model_error(tmp_path, "own:\n  - {name: a, theta_deg: '" + "x" * 500 + "'}\n")
    got = lines[0].split("(got ", 1)[1]
    assert len(got) <= 61 and "..." in got  # 60 characters and the closing parenthesis


def test_top_level_must_be_a_mapping(tmp_path: Path) -> None:
    lines = model_error(tmp_path, "- 1\n- 2\n")
    assert lines == [f"{tmp_path / 'situation.yaml'}:1:1: expected a mapping of keys "
                     "at the top level, got a list"]


def test_validate_model_without_a_file() -> None:
    with pytest.raises(ConfigError) as info:
        validate_model(Situation, {"own": 3}, path=None, index=None)
    assert info.value.lines == ["own: Input should be a valid list (got 3)"]
    assert info.value.path is None
