"""Trial CSV files (gsscli.configs.trials): good rows in, bad rows reported by line."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from gsscli.configs.trials import read_trials
from gsscli.errors import ConfigError

HEADER = "kick,x0_m,y0_m,heading_deg,x1_m,y1_m\n"


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "trials.csv"
    p.write_text(text, encoding="utf-8")
    return p


def test_good_rows_are_read_with_their_lines_and_extra_columns_ignored(tmp_path: Path) -> None:
    p = write(tmp_path, "note,kick,x0_m,y0_m,heading_deg,x1_m,y1_m,when\n"
                        "# measured on carpet B\n"
                        "a,forward,0,0,90,0.1,2.0,monday\n"
                        "\n"
                        "b,back,1,1,0,0.2,1.1,tuesday\n")
    ts = read_trials(p)
    assert ts.kick == ("forward", "back")
    assert ts.lines == (3, 5)
    assert ts.heading[0] == pytest.approx(math.pi / 2)
    assert list(ts.x1) == [0.1, 0.2] and ts.problems == ()


@pytest.mark.parametrize(("row", "message"), [
    ("forward,0,0,zero,1,1", "heading_deg: 'zero' is not a number"),
    ("forward,0,0,0,1", "y1_m: missing value"),
    (",0,0,0,1,1", "empty kick name"),
    ("forward,0,0,0,nan,1", "x1_m: 'nan' is not a finite number"),
    ("forward,0.5,0.5,0,0.5,0.5", "the ball did not move"),
    ("forward,0,0,0,5000,1", "beyond"),
])
def test_a_bad_row_is_reported_with_its_line_and_left_out(tmp_path: Path, row: str,
                                                          message: str) -> None:
    p = write(tmp_path, HEADER + "forward,0,0,0,2,0\n" + row + "\nforward,0,0,0,2.2,0\n")
    ts = read_trials(p)
    assert len(ts.kick) == 2 and ts.lines == (2, 4)
    assert len(ts.problems) == 1
    assert ts.problems[0].startswith(f"{p}:3: ") and message in ts.problems[0]


def test_a_file_without_good_rows_is_an_error(tmp_path: Path) -> None:
    p = write(tmp_path, HEADER + "forward,0,0,x,1,1\n")
    with pytest.raises(ConfigError) as err:
        read_trials(p)
    assert "no usable trial row" in err.value.lines[0]
    assert f"{p}:2:" in err.value.lines[1]


def test_a_missing_column_is_named(tmp_path: Path) -> None:
    p = write(tmp_path, "kick,x0_m,y0_m,x1_m,y1_m\nforward,0,0,1,1\n")
    with pytest.raises(ConfigError, match=r"missing column.*heading_deg"):
        read_trials(p)


def test_a_missing_file_is_a_config_error(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="cannot read"):
        read_trials(tmp_path / "nope.csv")
