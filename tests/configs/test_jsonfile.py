"""The guarded JSON / JSON Lines reader at its limits: exactly at a limit is read,
one past it is refused, and only a cut-short last line is let off as skippable."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from gsscli.configs.jsonfile import Limits, iter_jsonl, read_json
from gsscli.errors import LogFormatError

SMALL = Limits("test file", max_bytes=1000, max_line_bytes=100, max_depth=5)


def nested(depth: int) -> str:
    return "[" * (depth - 1) + '{"a": 1}' + "]" * (depth - 1)


def test_depth_at_the_limit_is_read_and_one_more_is_refused(tmp_path: Path) -> None:
    ok, deep = tmp_path / "ok.jsonl", tmp_path / "deep.jsonl"
    ok.write_text(nested(5) + "\n", encoding="utf-8")
    deep.write_text("1\n" + nested(6) + "\n", encoding="utf-8")
    assert [line.value for line in iter_jsonl(ok, SMALL)] == [json.loads(nested(5))]
    with pytest.raises(LogFormatError, match=rf"^{deep}:2: nested deeper than 5 levels"):
        list(iter_jsonl(deep, SMALL))
    doc = tmp_path / "doc.json"
    doc.write_text('{"x": ' + nested(5) + "}", encoding="utf-8")
    with pytest.raises(LogFormatError, match="nested deeper than 5 levels"):
        read_json(doc, SMALL)


def test_a_line_at_the_length_limit_is_read_and_one_byte_more_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "l.jsonl"
    at_limit = '"' + "x" * 98 + '"'  # 100 bytes, the newline not counted
    path.write_text(at_limit + "\n" + at_limit, encoding="utf-8")
    assert [line.no for line in iter_jsonl(path, SMALL)] == [1, 2]
    path.write_text(at_limit + '\n"' + "x" * 99 + '"\n', encoding="utf-8")
    with pytest.raises(LogFormatError, match=rf"^{path}:2: line is longer than 100 bytes"):
        list(iter_jsonl(path, SMALL))


def test_a_file_at_the_size_limit_is_read_and_one_byte_more_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "s.json"
    path.write_text('{"a": "' + "x" * 990 + '"}\n', encoding="utf-8")  # 1000 bytes
    assert read_json(path, SMALL) == {"a": "x" * 990}
    path.write_text('{"a": "' + "x" * 991 + '"}\n', encoding="utf-8")
    with pytest.raises(LogFormatError, match="too large for a test file"):
        read_json(path, SMALL)


def test_only_a_cut_short_last_line_may_be_binary(tmp_path: Path) -> None:
    path = tmp_path / "t.jsonl"
    path.write_bytes(b'{"a": 1}\n{"b": \xe9\0\0')
    first, last = iter_jsonl(path, SMALL)
    assert first.value == {"a": 1} and first.problem is None and not first.last_torn
    assert last.no == 2 and last.value is None and last.problem and last.last_torn
    path.write_bytes(b'{"b": \xe9}\n{"a": 1}\n')
    with pytest.raises(LogFormatError, match=rf"^{path}:1: not a text test file"):
        list(iter_jsonl(path, SMALL))


def test_invalid_json_and_nan_are_skippable_problems(tmp_path: Path) -> None:
    path = tmp_path / "p.jsonl"
    path.write_text('{"a": NaN}\nnope\n{"a": 2}\n', encoding="utf-8")
    lines = list(iter_jsonl(path, SMALL))
    assert [(ln.no, ln.value) for ln in lines] == [(1, None), (2, None), (3, {"a": 2})]
    assert "NaN" in str(lines[0].problem) and lines[1].problem and lines[1].text == "nope"


def test_missing_files(tmp_path: Path) -> None:
    missing = tmp_path / "none.json"
    assert read_json(missing, SMALL, missing_ok=True) is None
    assert list(iter_jsonl(missing, SMALL, missing_ok=True)) == []
    with pytest.raises(LogFormatError, match=rf"^{missing}: no such file"):
        read_json(missing, SMALL)
