"""The GSPRT: hand-computed and independently optimised LLRs, Wald's bounds, the
decision walk, the incremental gate, and the runner stopping a pairing identically
whatever the number of workers."""

from __future__ import annotations

import json
import math
import random
import threading
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy import optimize

from gsscli.tournament import load_tournament_config, run_tournament
from gsscli.tournament.analysis.sprt import llr, mle_with_mean, sprt_bounds, sprt_walk
from gsscli.tournament.engines import MatchTask
from gsscli.tournament.plan import make_plan
from gsscli.tournament.results import make_record
from gsscli.tournament.sequential import SprtGate, sprt_state


def _s(elo: float) -> float:
    return 1 / (1 + 10 ** (-elo / 400))


def test_wald_bounds() -> None:
    assert sprt_bounds(0.05, 0.05) == pytest.approx((-math.log(19), math.log(19)))
    assert sprt_bounds(0.05, 0.1) == pytest.approx((math.log(0.1 / 0.95), math.log(0.9 / 0.05)))


def test_llr_of_wins_and_losses_is_the_binomial_one() -> None:
    # No draws (regularised to 1e-3): nearly a binomial, whose MLE with mean s is
    # (1 - s, s): LLR = W log(s1/s0) + L log((1-s1)/(1-s0)). 7 W, 3 L, 0 vs 100 Elo:
    # s1 = 1/(1 + 10**-0.25) = 0.640065, so the LLR is 0.742678.
    s0, s1 = 0.5, _s(100)
    hand = 7 * math.log(s1 / s0) + 3 * math.log((1 - s1) / (1 - s0))
    assert hand == pytest.approx(0.74268, abs=1e-4)
    assert llr([3, 0, 7], 0, 100) == pytest.approx(hand, abs=2e-3)


def test_mle_keeps_a_distribution_that_has_the_mean() -> None:
    p = mle_with_mean([0, 0.5, 1], [0.25, 0.5, 0.25], 0.5)
    assert p == pytest.approx([0.25, 0.5, 0.25])


def _llr_by_optimisation(counts: list[float], elo0: float, elo1: float) -> float:
    """Maximise the multinomial likelihood under the mean constraint with SLSQP."""
    c = np.where(np.array(counts, float) == 0, 1e-3, np.array(counts, float))
    a = np.linspace(0, 1, c.size)

    def best(s: float) -> float:
        cons = [{"type": "eq", "fun": lambda p: p.sum() - 1},
                {"type": "eq", "fun": lambda p: (p * a).sum() - s}]
        res = optimize.minimize(lambda p: -(c * np.log(p)).sum(), np.full(c.size, 1 / c.size),
                                constraints=cons, bounds=[(1e-12, 1)] * c.size,
                                method="SLSQP", options={"ftol": 1e-14, "maxiter": 1000})
        return float(-res.fun)

    return best(_s(elo1)) - best(_s(elo0))


@pytest.mark.parametrize("counts", [[2, 3, 7, 8, 12], [0, 1, 10, 4, 1], [5, 5, 5, 5, 5],
                                    [4, 0, 9, 0, 3]])
def test_llr_matches_an_independent_constrained_mle(counts: list[int]) -> None:
    assert llr(counts, 0.0, 50.0) == pytest.approx(_llr_by_optimisation(counts, 0, 50),
                                                   abs=1e-5)


def test_walk_waits_for_min_units_then_stops_at_the_first_crossing() -> None:
    # All WW: the LLR for 0 vs 200 Elo grows by log(p1/p0) of the top class a pair.
    ww = [4] * 30
    early = sprt_walk(ww, 5, 0, 200, 0.05, 0.05, min_units=1)
    late = sprt_walk(ww, 5, 0, 200, 0.05, 0.05, min_units=12)
    assert early.result == late.result == "H1"
    assert early.stopped_at is not None and early.stopped_at < 11
    assert late.stopped_at == 11 and late.units == 12
    assert late.llr == pytest.approx(llr([0, 0, 0, 0, 12], 0, 200))
    mixed = sprt_walk([0, 4] * 5, 5, 0, 200, 0.05, 0.05, min_units=1)
    assert mixed.result == "continue" and mixed.stopped_at is None and mixed.units == 10
    losing = sprt_walk([0] * 30, 5, 0, 200, 0.05, 0.05, min_units=4)
    first = next(k for k in range(4, 30) if llr([k, 0, 0, 0, 0], 0, 200) <= -math.log(19))
    assert losing.result == "H0" and losing.stopped_at == first - 1


# --- the runner ----------------------------------------------------------------------

CONFIG = """\
name: sprt
teams:
  - {{name: A, strategy: greedy}}
  - {{name: B, strategy: greedy}}
pairings:
  - teams: [A, B]
    matches: {matches}
    sprt: {{elo0: {elo0}, elo1: {elo1}, alpha: 0.05, beta: 0.05, min_seeds: 6}}
    expect: {{sprt: H1}}
seed: 3
match: {{half_length_s: 30, halves: 2}}
"""


def fake_task(task: MatchTask) -> dict[str, Any]:
    """A match decided by its seed alone: A wins unless seed % 5 == 0 (then loses),
    so the result depends on nothing but the spec."""
    spec = task.spec
    win = spec.seed % 5 != 0
    result = {"seed": spec.seed, "swap_ends": spec.swap_ends, "teams": ["A", "B"],
              "strategies": ["greedy", "greedy"], "score": [2, 0] if win else [0, 1],
              "stats": {}}
    return make_record(spec, result, {"wall_s": 0.0, "worker": 0, "finished": ""})


def _write(tmp: Path, matches: int = 200, elo1: int = 150, elo0: int = 0) -> Path:
    path = tmp / "sprt.yaml"
    path.write_text(CONFIG.format(matches=matches, elo1=elo1, elo0=elo0), encoding="utf-8")
    return path


def _independent_stop(cfg_path: Path) -> int | None:
    """The stopping seed recomputed from the seeds alone, as in the docs."""
    plan = make_plan(load_tournament_config(cfg_path))
    p = plan.pairings[0]
    counts = [0] * 5
    for u in range(p.matches // 2):
        cls = sum(2 if plan.spec(0, m).seed % 5 != 0 else 0 for m in (2 * u, 2 * u + 1))
        counts[cls] += 1
        if u + 1 >= 6:
            v = llr(counts, 0, 150)
            if v >= math.log(19) or v <= -math.log(19):
                return u
    return None


def test_the_runner_stops_at_the_seed_the_test_decides(tmp_path: Path) -> None:
    path = _write(tmp_path)
    cfg = load_tournament_config(path)
    stop = _independent_stop(path)
    assert stop is not None and stop < 99
    out = run_tournament(cfg, tmp_path / "serial", workers=1, task_fn=fake_task)
    p = out.summary["pairings"][0]
    assert p["sprt"]["result"] == "H1" and p["sprt"]["stopped_at_seed"] == stop
    assert p["sprt"]["llr"] >= p["sprt"]["upper"]
    assert p["matches_done"] == p["matches_needed"] == 2 * (stop + 1)
    assert out.summary["complete"] and out.summary["expectations"]["passed"]
    # One worker schedules nothing past the stop.
    assert out.played == 2 * (stop + 1)
    assert not (tmp_path / "serial" / "rejected.jsonl").exists()
    lines = (tmp_path / "serial" / "results.jsonl").read_text().splitlines()
    assert len(lines) == 2 * (stop + 1)
    assert p["summary"]["pentanomial"] == list(p["sprt"]["counts"])


class _Shuffled:
    """An engine that holds up to ``slots`` tasks and finishes them in a random order,
    as many workers would (a held batch is also released by a timer, so the runner
    never waits on it forever); results still come from the task alone."""

    def __init__(self, slots: int, seed: int) -> None:
        self.slots = slots
        self.rng = random.Random(seed)
        self.held: list[Any] = []
        self.lock = threading.Lock()

    def submit(self, fn: Any, task: MatchTask) -> Any:
        from concurrent.futures import Future

        fut: Future[dict[str, Any]] = Future()
        with self.lock:
            self.held.append((fut, fn, task))
            full = len(self.held) >= self.slots or self.rng.random() < 0.3
        if full:
            self._release()
        else:
            threading.Timer(0.01, self._release).start()
        return fut

    def _release(self) -> None:
        with self.lock:
            batch, self.held = self.held, []
        self.rng.shuffle(batch)
        for fut, fn, task in batch:
            fut.set_result(fn(task))

    def close(self) -> None:
        self._release()

    def abort(self) -> None:
        self.held = []


def test_results_do_not_depend_on_workers_or_finishing_order(tmp_path: Path) -> None:
    cfg = load_tournament_config(_write(tmp_path))
    serial = run_tournament(cfg, tmp_path / "a", workers=1, task_fn=fake_task)
    shuffled = run_tournament(cfg, tmp_path / "b", engine=_Shuffled(7, 1), task_fn=fake_task)
    assert json.dumps(serial.summary) == json.dumps(shuffled.summary)

    def strip(folder: Path) -> list[dict[str, Any]]:
        recs = [json.loads(x) for x in (folder / "results.jsonl").read_text().splitlines()]
        return [{k: v for k, v in r.items() if k != "timing"} for r in recs]

    assert strip(tmp_path / "a") == strip(tmp_path / "b")


@pytest.mark.parametrize("min_seeds", [6, 40])
def test_gate_agrees_with_the_walk_in_any_arrival_order(tmp_path: Path, min_seeds: int) -> None:
    path = _write(tmp_path)
    path.write_text(path.read_text().replace("min_seeds: 6", f"min_seeds: {min_seeds}"))
    plan = make_plan(load_tournament_config(path))
    recs = {(0, s.match): fake_task(MatchTask(s, None)) for s in plan.specs()}  # type: ignore[arg-type]
    state = sprt_state(plan, plan.pairings[0], recs)
    order = list(recs.values())
    random.Random(2).shuffle(order)
    gate = SprtGate(plan)
    for r in order:
        gate.add(r)
    assert state is not None and state.stopped_at is not None
    assert state.stopped_at >= min_seeds - 1
    assert gate.stopped_at(0) == state.stopped_at


def test_expect_sprt_fails_unless_h1_was_accepted(tmp_path: Path) -> None:
    # An 80 % winner (about +240 Elo) tested for 400 against 800: never H1.
    cfg = load_tournament_config(_write(tmp_path, matches=16, elo0=400, elo1=800))
    out = run_tournament(cfg, tmp_path / "o", workers=1, task_fn=fake_task)
    p = out.summary["pairings"][0]
    assert p["sprt"]["result"] != "H1"
    assert not out.summary["expectations"]["passed"]
    assert "sequential test (SPRT)" in out.summary["expectations"]["failures"][0]


def test_expect_sprt_needs_an_sprt_block(tmp_path: Path) -> None:
    from gsscli.errors import ConfigError

    path = tmp_path / "bad.yaml"
    path.write_text(CONFIG.format(matches=10, elo1=100, elo0=0).replace(
        "    sprt: {elo0: 0, elo1: 100, alpha: 0.05, beta: 0.05, min_seeds: 6}\n", ""))
    with pytest.raises(ConfigError):
        load_tournament_config(path)
