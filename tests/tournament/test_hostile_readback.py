"""Issue 9 item 5: the files a tournament folder holds are read back under limits.

`gss report` (and `gss tournament --resume`) on a folder whose ``results.jsonl`` or
``manifest.json`` is a device, a folder, a FIFO, too large, nested 100,000 levels
deep, one huge line, binary, not UTF-8, or a manifest edited to absurd numbers:
exit 2 with one or two ``error:`` lines naming the file, no traceback. Each runs as
a subprocess with a timeout: a timeout firing (a hang, or reading /dev/zero for
ever) is the failure, not a measure of speed. The /dev/zero cases run under a
1.5 GB address-space limit, so reading the file whole would fail.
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

from gsscli.configs.jsonfile import RESULTS
from gsscli.tournament.config import TournamentConfig, load_tournament_config
from gsscli.tournament.folder import Folder
from gsscli.tournament.plan import TournamentPlan, make_plan
from gsscli.tournament.results import ResultsWriter, make_record

ROOT = Path(__file__).resolve().parents[2]
MEMORY_LIMIT = 1536 * 2**20  # bytes of address space for the /dev/zero cases

CONFIG = """\
name: hostile
teams:
  - {name: A, strategy: greedy}
  - {name: B, strategy: greedy}
pairings: [[A, B]]
matches: 2
seed: 4
match: {half_length_s: 2, halves: 1}
"""


def _limit_memory() -> None:
    resource.setrlimit(resource.RLIMIT_AS, (MEMORY_LIMIT, MEMORY_LIMIT))


def gss(*args: str | Path, limit_memory: bool = False) -> subprocess.CompletedProcess[str]:
    """Run ``gss`` in a fresh process; TimeoutExpired (a hang) fails the test."""
    env = {**os.environ, "PYTHONPATH": str(ROOT), "OPENBLAS_NUM_THREADS": "1"}
    return subprocess.run([sys.executable, "-m", "gsscli", *map(str, args)],
                          capture_output=True, text=True, timeout=20, env=env,
                          preexec_fn=_limit_memory if limit_memory else None)


def assert_refused(res: subprocess.CompletedProcess[str], path: Path, *words: str) -> None:
    """Exit 2, one or two `error:` lines naming ``path`` and saying ``words``."""
    assert res.returncode == 2, (res.returncode, res.stderr[-2000:])
    assert "Traceback" not in res.stderr and "Traceback" not in res.stdout, res.stderr[-2000:]
    lines = res.stderr.strip().splitlines()
    assert 1 <= len(lines) <= 2 and all(ln.startswith("error: ") for ln in lines), lines
    assert str(path) in lines[0], lines
    for w in words:
        assert w in res.stderr, (w, lines)


def _plan_and_config(tmp_path: Path) -> tuple[TournamentConfig, TournamentPlan, Path]:
    cfg_file = tmp_path / "t.yaml"
    cfg_file.write_text(CONFIG, encoding="utf-8")
    cfg = load_tournament_config(cfg_file)
    return cfg, make_plan(cfg), cfg_file


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    """A finished two-match tournament folder, written as `gss tournament` writes it."""
    cfg, plan, _ = _plan_and_config(tmp_path)
    out = tmp_path / "out"
    Folder(out).prepare(cfg, plan, resume=False, workers=1, config_file=None)
    with ResultsWriter(out / "results.jsonl") as w:
        for spec in plan.specs():
            result = {"teams": ["A", "B"], "strategies": ["greedy", "greedy"], "score": [1, 0],
                      "half_scores": [[1, 0]], "duration_s": 2.0, "stats": {},
                      "seed": spec.seed, "events_count": 0, "swap_ends": spec.swap_ends}
            w.write(make_record(spec, result, {"wall_s": 0.0, "worker": 0}))
    return out


def test_the_intact_folder_reports_under_the_memory_limit(folder: Path) -> None:
    # The control: the limit leaves room for a normal report.
    res = gss("report", folder, "--format", "json", limit_memory=True)
    assert res.returncode == 0, res.stderr
    assert json.loads(res.stdout)["matches_done"] == 2


# ---- results.jsonl ------------------------------------------------------------------

def _replace(path: Path, make: Callable[[Path], Any]) -> None:
    path.unlink()
    make(path)


def _write(data: bytes) -> Callable[[Path], Any]:
    return lambda p: p.write_bytes(data)


def _sparse(size: int) -> Callable[[Path], Any]:
    def make(p: Path) -> None:
        with p.open("wb") as fh:
            fh.truncate(size)
    return make


_garbage = random.Random(9).randbytes(200_000)
_deep = b"[" * 100_000 + b"]" * 100_000 + b"\n"

HOSTILE_RESULTS = {
    "symlink to /dev/zero": (lambda p: p.symlink_to("/dev/zero"), ["character device"]),
    "a folder": (lambda p: p.mkdir(), ["is a directory"]),
    "a FIFO": (lambda p: os.mkfifo(p), ["FIFO"]),
    "nested 100k levels": (_write(_deep), [":1:", "nested deeper than 64 levels"]),
    "nested 100k levels in an object, line 2": (
        _write(b'{"a": 1}\n{"pairing": ' + _deep.strip() + b"}\n"), [":2:", "nested deeper"]),
    "one 20 MB line": (_write(b'{"a": "' + b"x" * 20_000_000 + b'"}\n'),
                       [":1:", "longer than 1 MB"]),
    "20 MB without a newline": (_write(b"1" * 20_000_000), [":1:", "longer than 1 MB"]),
    "binary garbage": (_write(_garbage), [":1:", "not a text results file"]),
    "non-UTF-8": (_write('{"teams": ["Gärtner"]}\n'.encode("latin-1")),
                  [":1:", "invalid UTF-8"]),
    "sparse, over the size limit": (_sparse(RESULTS.max_bytes + 1), ["too large", "512 MB"]),
    "200 lines of junk": (_write(b"junk\n" * 200), ["more than 100 lines cannot be used"]),
}


@pytest.mark.parametrize("case", HOSTILE_RESULTS, ids=list(HOSTILE_RESULTS))
def test_gss_report_refuses_a_hostile_results_file(folder: Path, case: str) -> None:
    make, words = HOSTILE_RESULTS[case]
    results = folder / "results.jsonl"
    _replace(results, make)
    res = gss("report", folder, limit_memory=True)
    assert_refused(res, results, *words)


def test_gss_tournament_resume_refuses_a_results_link_to_dev_zero(tmp_path: Path,
                                                                   folder: Path) -> None:
    results = folder / "results.jsonl"
    _replace(results, lambda p: p.symlink_to("/dev/zero"))
    res = gss("tournament", tmp_path / "t.yaml", "--out", folder, "--resume", "--workers", "1",
              limit_memory=True)
    assert_refused(res, results, "character device")


def test_a_torn_last_line_is_still_skipped_with_a_warning(folder: Path) -> None:
    # A crash cuts the last write short, even into NUL bytes (a block the file
    # system never wrote): reported and skipped, as before, not refused.
    results = folder / "results.jsonl"
    with results.open("ab") as fh:
        fh.write(b'{"pairing": 0, "ma\0\0\0\0')
    res = gss("report", folder, "--format", "json")
    assert res.returncode == 0, res.stderr
    assert f"{results}:3: not valid JSON" in res.stderr
    assert json.loads(res.stdout)["matches_done"] == 2


# ---- manifest.json ------------------------------------------------------------------

def _edit_manifest(folder: Path, edit: Callable[[dict[str, Any]], Any]) -> Path:
    path = folder / "manifest.json"
    data = json.loads(path.read_text(encoding="utf-8"))
    edit(data)
    path.write_text(json.dumps(data), encoding="utf-8")
    return path


def _set_matches(value: Any) -> Callable[[dict[str, Any]], Any]:
    return lambda d: d["plan"]["pairings"][0].update(matches=value)


MANIFEST_EDITS = {
    "1e12 matches": (_set_matches(1e12), ["plan.pairings[0].matches", "valid integer"]),
    "10**12 matches": (_set_matches(10**12), ["plan.pairings[0].matches", "100000"]),
    "negative matches": (_set_matches(-3), ["plan.pairings[0].matches"]),
    "matches as a string": (_set_matches("2"), ["plan.pairings[0].matches"]),
    "2.5 matches": (_set_matches(2.5), ["plan.pairings[0].matches"]),
    "negative seed": (lambda d: d["plan"].update(seed=-1), ["plan.seed"]),
    "a pairing of unknown teams": (lambda d: d["plan"]["pairings"][0].update(teams=["A", "Z"]),
                                   ["'Z'"]),
    "runs not a list": (lambda d: d.update(runs="x"), ["runs"]),
    "no plan": (lambda d: d.pop("plan"), ["plan"]),
    "another format": (lambda d: d.update(format="x/9"), ["not a gsscli tournament manifest"]),
}


@pytest.mark.parametrize("case", MANIFEST_EDITS, ids=list(MANIFEST_EDITS))
def test_gss_report_refuses_an_edited_manifest(folder: Path, case: str) -> None:
    edit, words = MANIFEST_EDITS[case]
    path = _edit_manifest(folder, edit)
    assert_refused(gss("report", folder), path, *words)


HOSTILE_MANIFESTS = {
    "symlink to /dev/zero": (lambda p: p.symlink_to("/dev/zero"), ["character device"]),
    "a folder": (lambda p: p.mkdir(), ["is a directory"]),
    "a FIFO": (lambda p: os.mkfifo(p), ["FIFO"]),
    "nested 100k levels": (_write(b'{"format": "gsscli-tournament/1", "x": '
                                  + _deep.strip() + b"}"), ["nested deeper than 64 levels"]),
    "binary garbage": (_write(_garbage), ["not a JSON manifest"]),
    "non-UTF-8": (_write(b'{"format": "caf\xe9"}'), ["invalid UTF-8"]),
    "not JSON": (_write(b'{"format": '), [":1:", "not valid JSON"]),
    "NaN": (_write(b'{"format": NaN}'), ["NaN"]),
    "a list": (_write(b"[1, 2]"), ["expected a JSON object"]),
    "sparse, 100 MB": (_sparse(100 * 2**20), ["too large", "16 MB"]),
}


@pytest.mark.parametrize("case", HOSTILE_MANIFESTS, ids=list(HOSTILE_MANIFESTS))
def test_gss_report_refuses_a_hostile_manifest(folder: Path, case: str) -> None:
    make, words = HOSTILE_MANIFESTS[case]
    path = folder / "manifest.json"
    _replace(path, make)
    assert_refused(gss("report", folder, limit_memory=True), path, *words)
