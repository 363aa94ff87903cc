"""What the tournament's parent and its forkserver import, and what the workers inherit."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from gsscli.tournament import forkserver


def _run(code: str) -> str:
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         timeout=600, check=True)
    return out.stdout.strip()


def test_the_parent_imports_neither_numba_nor_the_match_loop() -> None:
    # The parent reads match configs and plans; it never plays a match itself.
    got = _run("import sys, gsscli.tournament.runner, gsscli.sim\n"
               "print(sorted(m for m in ('numba', 'gsscli.sim.match') if m in sys.modules))")
    assert got == "[]"


def test_the_parent_hands_out_the_first_matches_before_it_imports_the_statistics(
        tmp_path: Path) -> None:
    # The summary's statistics (with scipy.special, ~0.2 s) are imported beside the first
    # matches, not before them: the workers' forkserver is ready sooner than that since
    # the simulator is compiled ahead of time. An engine that plays each task as it is
    # handed over notes whether the summary's module was there at each hand-over.
    cfg = tmp_path / "t.yaml"
    cfg.write_text("name: tiny\nteams:\n  - {name: A, strategy: greedy}\n"
                   "  - {name: B, strategy: greedy}\npairings:\n  - teams: [A, B]\n"
                   "matches: 4\nseed: 1\nmatch: {half_length_s: 2, halves: 2}\n",
                   encoding="utf-8")
    got = _run(
        "import sys\n"
        "from concurrent.futures import Future\n"
        "from gsscli.tournament import load_tournament_config, run_tournament\n"
        "seen = []\n"
        "class Engine:\n"
        "    slots = 1\n"
        "    def submit(self, fn, task):\n"
        "        seen.append('gsscli.tournament.summary' in sys.modules)\n"
        "        fut = Future(); fut.set_result(fn(task)); return fut\n"
        "    def close(self): pass\n"
        "    def abort(self): pass\n"
        f"out = run_tournament(load_tournament_config({str(cfg)!r}), {str(tmp_path / 'o')!r},\n"
        "                     engine=Engine())\n"
        "print(out.status, seen)")
    assert got == "complete [False, True, True, True]"


def test_play_match_is_still_importable_from_the_package() -> None:
    got = _run("from gsscli.sim import play_match\nprint(play_match.__module__)")
    assert got == "gsscli.sim.match"


def test_the_preload_has_the_compiled_step_loaded_and_no_statistics() -> None:
    # Workers forked from the server inherit this: the simulator's and the decision
    # kernels' extensions loaded (the match loop played), Numba and scipy not.
    got = _run("import sys, gsscli.tournament.preload\n"
               "from gsscli.model import native\n"
               "from gsscli.sim import jit\n"
               "print('gsscli.sim.match' in sys.modules, jit.EXTENSION is not None,\n"
               "      native.kernels.cache_info().currsize, 'numba' in sys.modules,\n"
               "      'scipy.special' in sys.modules)")
    assert got == "True True 1 False False"


@pytest.mark.skipif(not forkserver.available(), reason="no forkserver on this platform")
def test_start_is_idempotent_and_names_the_preload() -> None:
    ctx = forkserver.start()
    again = forkserver.start()
    assert ctx is again and ctx.get_start_method() == "forkserver"
    assert forkserver.PRELOAD == ["gsscli.tournament.preload"]
