"""A small soak (scripts/soak.py): 60 short matches, three random kill -9 / Ctrl-C
stops with --resume after each; no match lost or duplicated, no process left
behind, the parent's memory flat. The 1000-match version is the script itself."""

from __future__ import annotations

import importlib.util
from pathlib import Path
from types import ModuleType

import pytest

ROOT = Path(__file__).resolve().parents[2]


def _soak_module() -> ModuleType:
    spec = importlib.util.spec_from_file_location("gss_soak", ROOT / "scripts" / "soak.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow
def test_soak_60_matches_three_stops(tmp_path: Path) -> None:
    soak = _soak_module()
    report = soak.soak(matches=60, stops=3, workers=2, half_length=2.0, seed=3,
                       out=tmp_path / "out", verbose=False)
    assert report["ok"], report["problems"]
    check = report["check"]
    assert check["planned"] == 60 and check["lines"] == 60
    assert check["missing"] == check["duplicated"] == check["unplanned"] == []
    assert check["status"] == "complete"
    assert report["stops"] == 3 and check["runs"] == 4
    assert all(c["left_behind"] == [] for c in report["cycles"])


def test_soak_check_finds_lost_and_duplicated_matches(tmp_path: Path) -> None:
    """The soak's verdict is only as good as its check: a lost and a doubled match
    must both be seen."""
    import json

    soak = _soak_module()
    manifest = {"status": "complete", "runs": [{}],
                "plan": {"pairings": [{"index": 0, "matches": 3}]}}
    (tmp_path / "manifest.json").write_text(json.dumps(manifest))
    lines = [{"pairing": 0, "match": 0}, {"pairing": 0, "match": 2},
             {"pairing": 0, "match": 2}]
    (tmp_path / "results.jsonl").write_text("".join(json.dumps(r) + "\n" for r in lines))
    check = soak.check_results(tmp_path)
    assert check["missing"] == [(0, 1)] and check["duplicated"] == [(0, 2)]
    assert check["planned"] == 3 and check["lines"] == 3
