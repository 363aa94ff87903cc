"""Issue 9 item 5: `gss replay` reads a match log under limits (gsscli.configs.jsonfile).

A log path that is a device, a folder or a FIFO, a log too large, nested 100,000
levels deep, one huge line, binary, not UTF-8, cut short, or with a header of the
wrong shape: exit 2 with one or two ``error:`` lines naming the file, no traceback.
Each runs as a subprocess with a timeout: a timeout firing (a hang, or reading
/dev/zero for ever) is the failure, not a measure of speed. The /dev/zero case and
its control run under a 1.5 GB address-space limit, so reading the file whole
would fail.
"""

from __future__ import annotations

import json
import os
import random
import resource
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from gsscli.configs.jsonfile import MATCH_LOG
from gsscli.sim import load_match_config, play_match
from gsscli.sim.log import JsonlWriter

ROOT = Path(__file__).resolve().parents[2]
MEMORY_LIMIT = 1536 * 2**20  # bytes of address space


def _limit_memory() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


def replay(log: Path, out: Path) -> subprocess.CompletedProcess[str]:
    """`gss replay LOG -o OUT` in a fresh, memory-limited process; a hang fails the test."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "OPENBLAS_NUM_THREADS": "1"}
    return subprocess.run([sys.executable, "-m", "gsscli", "replay", str(log), "-o", str(out)],
                          capture_output=True, text=True, timeout=20, env=env,
                          preexec_fn=_limit_memory)


@pytest.fixture(scope="module")
def real_log(tmp_path_factory: pytest.TempPathFactory) -> bytes:
    """The bytes of a short real match log with decisions (`gss match --log --decisions`)."""
    cfg = load_match_config(ROOT / "configs" / "match.yaml")
    cfg = cfg.model_copy(update={"half_length_s": 20.0})
    path = tmp_path_factory.mktemp("log") / "m.jsonl"
    with JsonlWriter(path) as log:
        play_match(cfg, 3, log=log, record_decisions=True)
    return path.read_bytes()


def test_the_real_log_replays_under_the_memory_limit(tmp_path: Path, real_log: bytes) -> None:
    # The control: the limit leaves room for a normal replay.
    log = tmp_path / "m.jsonl"
    log.write_bytes(real_log)
    res = replay(log, tmp_path / "m.html")
    assert res.returncode == 0, res.stderr
    assert (tmp_path / "m.html").stat().st_size > 0


def _lines(real: bytes) -> list[bytes]:
    return real.splitlines(keepends=True)


def _header_with(**kw: Any) -> Callable[[bytes], bytes]:
    def make(real: bytes) -> bytes:
        lines = _lines(real)
        header = json.loads(lines[0]) | kw
        return json.dumps(header).encode() + b"\n" + b"".join(lines[1:])
    return make


_deep = b"[" * 100_000 + b"]" * 100_000

# name: (the log's bytes from the real log's, words the error must say)
HOSTILE_CONTENT: dict[str, tuple[Callable[[bytes], bytes], list[str]]] = {
    "nested 100k levels": (lambda r: _deep + b"\n", [":1:", "nested deeper than 64 levels"]),
    "nested 100k levels on line 3": (
        lambda r: b"".join(_lines(r)[:2]) + b'{"t": 1, "type": "frame", "ball": ' + _deep
        + b"}\n" + b"".join(_lines(r)[2:]), [":3:", "nested deeper than 64 levels"]),
    "one 20 MB line": (lambda r: b'{"a": "' + b"x" * 20_000_000 + b'"}\n',
                       [":1:", "longer than 1 MB"]),
    "binary garbage": (lambda r: random.Random(5).randbytes(200_000), [":1:", "not a text"]),
    "non-UTF-8 on line 4": (
        lambda r: b"".join(_lines(r)[:3]) + '{"type": "Gärtner"}\n'.encode("latin-1")
        + b"".join(_lines(r)[3:]), [":4:", "invalid UTF-8"]),
    "cut short": (lambda r: r[:len(r) - 40], ["not a JSON line", "cut short"]),
    "NaN in a record": (lambda r: _lines(r)[0] + b'{"t": NaN, "type": "end"}\n',
                        [":2:", "NaN"]),
    "a list for a record": (lambda r: b"[1, 2]\n" + r, [":1:", "not a log record"]),
    "teams as names": (_header_with(teams=["A", "B"]), [":1:", "'teams'"]),
    "one team": (_header_with(teams=[{"name": "A", "strategy": "gss"}]), [":1:", "'teams'"]),
    "radii not numbers": (_header_with(robot_radius_m="big"), [":1:", "robot_radius_m"]),
    "kicks a list": (_header_with(kicks=[1]), [":1:", "'kicks'"]),
    "no header": (lambda r: b"".join(_lines(r)[1:]), [":1:", "not a header"]),
}


@pytest.mark.parametrize("case", HOSTILE_CONTENT, ids=list(HOSTILE_CONTENT))
def test_gss_replay_refuses_a_hostile_log(tmp_path: Path, real_log: bytes, case: str) -> None:
    make, words = HOSTILE_CONTENT[case]
    log = tmp_path / "m.jsonl"
    log.write_bytes(make(real_log))
    assert_refused(replay(log, tmp_path / "m.html"), log, *words)


def _sparse(p: Path) -> None:
    with p.open("wb") as fh:
        fh.truncate(MATCH_LOG.max_bytes + 1)


HOSTILE_PATHS: dict[str, tuple[Callable[[Path], Any], list[str]]] = {
    "symlink to /dev/zero": (lambda p: p.symlink_to("/dev/zero"), ["character device"]),
    "a folder": (lambda p: p.mkdir(), ["is a directory"]),
    "a FIFO": (lambda p: os.mkfifo(p), ["FIFO"]),
    "sparse, over the size limit": (_sparse, ["too large", "64 MB"]),
    "missing": (lambda p: None, ["no such file"]),
}


@pytest.mark.parametrize("case", HOSTILE_PATHS, ids=list(HOSTILE_PATHS))
def test_gss_replay_refuses_a_log_that_is_no_regular_file(tmp_path: Path, case: str) -> None:
    make, words = HOSTILE_PATHS[case]
    log = tmp_path / "m.jsonl"
    make(log)
    out = tmp_path / "m.html"
    assert_refused(replay(log, out), log, *words)
    assert not out.exists()


def assert_refused(res: subprocess.CompletedProcess[str], path: Path, *words: str) -> None:
    """Exit 2, one or two `error:` lines naming ``path`` and saying ``words``."""
    assert res.returncode == 2, (res.returncode, res.stderr[-2000:])
    assert "Traceback" not in res.stderr and "Traceback" not in res.stdout, res.stderr[-2000:]
    lines = res.stderr.strip().splitlines()
    assert 1 <= len(lines) <= 2 and all(ln.startswith("error: ") for ln in lines), lines
    assert str(path) in lines[0], lines
    for w in words:
        assert w in res.stderr, (w, lines)
