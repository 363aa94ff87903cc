"""`gss bench`'s verdicts: each figure beside its issue-12 target, PASS only when met."""

from __future__ import annotations

from pathlib import Path

from gsscli.bench import TARGETS, verdicts


def _res(decision_ms: float, realtime: float, ratio: float) -> dict:
    return {"decisions": [{"decision_ms": decision_ms}, {"decision_ms": 9.0},
                          {"decision_ms": 0.1}],
            "gss": {"evals_per_s_grid": 11e6, "evals_per_s_100k": 9e6},
            "cli": {"ratio": ratio},
            "match": {"realtime_factor": realtime},
            "table1": {"workers_2_s": 2.5, "workers_1_s": 4.5, "speedup": 1.8}}


def test_each_figure_is_judged_against_its_target_in_the_right_direction():
    rows = {r["figure"]: r for r in verdicts(_res(0.3, 5000.0, 2.1))}
    assert rows["decision_ms"]["value"] == 0.3  # the median over situations
    assert rows["decision_ms"]["pass"]  # ≤ 0.4 ms
    assert rows["match_realtime"]["pass"]  # ≥ 5000×, the bound itself passes
    assert not rows["decide_vs_numpy"]["pass"]  # 2.1 > 2.0
    assert rows["evals_grid"]["pass"] and not rows["evals_100k"]["pass"]
    assert rows["table1_s"]["pass"] and not rows["workers_speedup"]["pass"]
    for r in rows.values():
        assert (r["op"], r["target"]) == TARGETS[r["figure"]][:2]


def test_a_bound_measured_in_the_run_says_whether_the_target_is_within_reach():
    # The bounds are on the target's side: an upper one for a figure judged >=, a lower
    # one for a figure judged <=; `reachable` is False where the target lies beyond.
    res = _res(0.3, 5000.0, 2.5)
    res["floor"] = {"max_evals_per_s": 20e6}  # ≥ 10 M is within reach
    res["cli"]["stack_ratio"] = 2.25  # ≤ 2.0 is not: the floor is above it
    res["table1"]["speedup_bound"] = 1.75  # ≥ 1.9 is not: the bound is below it
    rows = {r["figure"]: r for r in verdicts(res)}
    assert (rows["evals_grid"]["bound"], rows["evals_grid"]["reachable"]) == (20e6, True)
    assert (rows["evals_100k"]["bound"], rows["evals_100k"]["reachable"]) == (20e6, True)
    assert (rows["decide_vs_numpy"]["bound"], rows["decide_vs_numpy"]["reachable"]) == (2.25,
                                                                                       False)
    assert (rows["workers_speedup"]["bound"], rows["workers_speedup"]["reachable"]) == (1.75,
                                                                                       False)
    assert "bound" not in rows["decision_ms"] and "bound" not in rows["table1_s"]
    res["cli"]["stack_ratio"], res["table1"]["speedup_bound"] = 1.5, 2.1
    rows = {r["figure"]: r for r in verdicts(res)}
    assert rows["decide_vs_numpy"]["reachable"] and rows["workers_speedup"]["reachable"]


def test_a_figure_not_measured_gets_no_verdict():
    res = _res(0.5, 100.0, 1.0)
    del res["match"], res["table1"]
    names = {r["figure"] for r in verdicts(res)}
    assert "match_realtime" not in names and "table1_s" not in names
    assert not next(r for r in verdicts(res) if r["figure"] == "decision_ms")["pass"]


def test_the_baseline_comparison_pairs_old_and_new_runs(monkeypatch) -> None:
    # Old and new alternate; each ratio is the median of the pairwise old/new (times)
    # or new/old (rates) ratios. The timing functions are stubbed: no match is played.

    from gsscli import bench
    from gsscli.bench import processes

    here = processes._CHECKOUT
    calls: list[str] = []

    def wall(root: Path, what: str = "") -> float:
        calls.append("new" if root == here else "old")
        return 4.0 if root != here else 1.0

    def figures(root: Path, what: str = "") -> list[float]:
        return [2.0, 1e6, 2e6] if root != here else [0.5, 3e6, 8e6]

    monkeypatch.setattr(processes, "_match_wall", wall)
    monkeypatch.setattr(processes, "_decision_figures", figures)
    out = bench.bench_baseline("HEAD", repeats=2)
    assert calls == ["old", "new", "old", "new"]
    assert out["speedup"] == 4.0 and out["decision_speedup"] == 4.0
    assert out["evals_grid_speedup"] == 3.0 and out["evals_100k_speedup"] == 4.0
    assert out["old_decision_ms"] == [2.0, 2.0] and out["new_decision_ms"] == [0.5, 0.5]


def test_the_kernel_build_is_reported(monkeypatch) -> None:
    # The figures depend on the build: bench says which one ran, its level from its name.
    from types import SimpleNamespace

    from gsscli import bench
    from gsscli.model import native

    loaded = bench.kernel_build()
    if loaded["build"] == "aot":
        assert loaded["module"] == Path(native.kernels().__file__).name
    for name, cpu in (("gss_kernels_0123_x86_64_v2.cpython-311-x86_64-linux-gnu.so", "x86-64-v2"),
                      ("gss_kernels_0123.cpython-311-x86_64-linux-gnu.so", "generic")):
        module = SimpleNamespace(__file__=f"/cache/{name}")
        monkeypatch.setattr(native, "kernels", lambda m=module: m)
        assert bench.kernel_build() == {"build": "aot", "cpu": cpu, "module": name}
    monkeypatch.setattr(native, "kernels", lambda: SimpleNamespace())  # the JIT's namespace
    assert bench.kernel_build() == {"build": "jit", "cpu": "host", "module": ""}


def test_the_simulator_build_is_reported(monkeypatch) -> None:
    from gsscli import bench
    from gsscli.sim import jit

    if jit.EXTENSION is not None:
        assert bench.simulator_build() == {
            "build": "aot", "cpu": native_level(jit.EXTENSION.__file__),
            "module": Path(jit.EXTENSION.__file__).name}
    monkeypatch.setattr(jit, "EXTENSION", None)  # GSSCLI_NATIVE=jit, or a failed build
    assert bench.simulator_build() == {"build": "jit", "cpu": "host", "module": ""}


def native_level(path: str) -> str:
    from gsscli.model.native import level_of

    return level_of(path) or "generic"


def test_the_floor_is_the_scorers_own_arc_tangent() -> None:
    from gsscli import bench

    paths = sorted((Path(__file__).resolve().parents[1] / "configs/situations").glob("*.yaml"))[:1]
    f = bench.bench_floor(paths)
    assert f["atan2_per_position"] == 14.0  # 4 + 4 robots (eq. 8), 2 bearings, 4 posts
    assert 0.0 < f["atan2_ns"] and 0.0 < f["libm_atan2_ns"]
    assert f["max_evals_per_s"] == 1e9 / (f["atan2_ns"] * 14.0)


def test_the_tournament_is_timed_in_turn_and_its_figures_are_medians(monkeypatch) -> None:
    # Rounds of (2 workers, 1 worker); each figure the median of its runs, the speed-up
    # the median of the rounds' ratios (not the ratio of the medians). No match is played
    # (and, with no results.jsonl written, no run is split into matches and the rest).
    from gsscli import bench
    from gsscli.bench import processes

    times = iter([3.0, 6.0, 2.0, 5.0, 4.0, 9.0])  # rounds: (3, 6), (2, 5), (4, 9)
    calls: list[str] = []

    def wall(cmd: list[str], what: str, **kw: object) -> float:
        calls.append(cmd[cmd.index("--workers") + 1])
        return next(times)

    monkeypatch.setattr(processes, "_wall", wall)
    out = bench.bench_tournament(Path("t.yaml"), rounds=3)
    assert calls == ["2", "1", "2", "1", "2", "1"]
    assert out["workers_2_runs_s"] == [3.0, 2.0, 4.0] and out["workers_2_s"] == 3.0
    assert out["workers_1_runs_s"] == [6.0, 5.0, 9.0] and out["workers_1_s"] == 6.0
    assert out["speedup"] == 2.25  # median of 2.0, 2.5, 2.25; 6 / 3 would be 2.0
    assert "matches_speedup" not in out and "workers_2_matches_s" not in out
    assert verdicts({"table1": out})[0]["figure"] == "table1_s"


def _record(match: int, worker: int, wall_s: float) -> dict:
    """A results.jsonl line as a tournament writes it (what read_results accepts)."""
    return {"pairing": 0, "match": match, "unit": match, "seed": 7 + match,
            "swap_ends": False, "teams": ["a", "b"], "score": [1, 0], "stats": {},
            "timing": {"wall_s": wall_s, "worker": worker, "finished": "2026-12-24T00:00:00"}}


def test_each_tournament_run_is_split_into_its_busiest_workers_matches_and_the_rest(
        monkeypatch) -> None:
    # The fake run writes the results.jsonl a real one would: per match its wall_s and
    # the worker's pid. The busiest worker's sum is the matches' part of the run.
    import json

    from gsscli import bench
    from gsscli.bench import processes

    rounds = iter([  # (wall, [(worker, wall_s), ...]) of (2 workers, 1 worker) × 2 rounds
        (3.0, [(11, 1.0), (12, 1.5), (11, 1.25)]), (5.0, [(7, 1.0), (7, 1.5), (7, 1.5)]),
        (2.0, [(21, 0.5), (22, 0.75), (22, 0.75)]), (4.0, [(8, 1.0), (8, 1.0), (8, 1.0)])])

    def wall(cmd: list[str], what: str, **kw: object) -> float:
        t, matches = next(rounds)
        out = Path(cmd[cmd.index("--out") + 1])
        out.mkdir(parents=True)
        (out / "results.jsonl").write_text("".join(
            json.dumps(_record(i, pid, w)) + "\n" for i, (pid, w) in enumerate(matches)))
        return t

    monkeypatch.setattr(processes, "_wall", wall)
    out = bench.bench_tournament(Path("t.yaml"), rounds=2)
    assert out["workers_2_matches_s"] == 1.875  # median of 2.25 (11: 1.0 + 1.25) and 1.5 (22)
    assert out["workers_1_matches_s"] == 3.5  # median of 4.0 and 3.0
    assert out["workers_2_fixed_s"] == 0.625  # median of 3.0 − 2.25 and 2.0 − 1.5
    assert out["workers_1_fixed_s"] == 1.0  # median of 5.0 − 4.0 and 4.0 − 3.0
    assert out["matches_speedup"] == (4 / 2.25 + 3 / 1.5) / 2  # the median of the two rounds'
    assert out["speedup"] == (5 / 3 + 4 / 2) / 2
    # Amdahl per round: T1 / (T2 − M2 + M1 / 2) = 5 / (0.75 + 2) and 4 / (0.5 + 1.5)
    assert out["speedup_bound"] == (5 / 2.75 + 4 / 2.0) / 2


def test_gss_decide_is_timed_in_turn_with_numpy_and_the_stack_it_cannot_do_without(
        monkeypatch) -> None:
    # decide, numpy, the stack (numpy, yaml, pydantic, one model; no gsscli) in turn
    # after one warm-up each; the ratios are medians of the rounds' ratios. The stack
    # snippet itself runs here once: it must be a program that works.
    import subprocess
    import sys

    from gsscli import bench
    from gsscli.bench import processes

    times = {"decide": iter([9.0, 0.30, 0.33, 0.36]), "numpy": iter([9.0, 0.10, 0.11, 0.09]),
             "stack": iter([9.0, 0.20, 0.25, 0.27])}
    order: list[str] = []

    def wall(cmd: list[str], what: str, **kw: object) -> float:
        kind = ("decide" if "decide" in cmd else "numpy" if cmd[-1] == "import numpy"
                else "stack")
        order.append(kind)
        return next(times[kind])

    monkeypatch.setattr(processes, "_wall", wall)
    out = bench.bench_cli(Path("s.yaml"), repeats=3)
    assert order == ["decide", "numpy", "stack"] * 4
    assert out["median_s"] == 0.33 and out["numpy_median_s"] == 0.10
    assert out["ratio"] == 3.0  # median of 3.0, 3.0, 4.0
    # the median of 2.0, 2.27 and 3.0 (the ratio of the medians would be 2.5)
    assert out["stack_median_s"] == 0.25 and out["stack_ratio"] == 0.25 / 0.11
    assert "gsscli" not in processes._STACK_SNIPPET
    done = subprocess.run([sys.executable, "-c", processes._STACK_SNIPPET + "print('ok')"],
                          capture_output=True, text=True)
    assert done.stdout == "ok\n", done.stderr


def test_the_busiest_worker_counts_only_records_with_a_wall_time() -> None:
    from gsscli.tournament.results import busiest_worker_s

    assert busiest_worker_s([]) is None
    assert busiest_worker_s([{"match": 0}, {"match": 1, "timing": {"worker": 3}}]) is None
    assert busiest_worker_s([_record(0, 3, 0.5), {"match": 1, "timing": None},
                             _record(1, 4, 0.75), _record(2, 3, 0.5)]) == 1.0


def test_the_match_figures_are_those_of_the_median_run(monkeypatch) -> None:
    from gsscli import bench
    from gsscli.sim import bench as sim_bench

    walls = iter([0.6, 0.2, 0.3, 0.4, 0.5])  # the median neither first, middle nor last
    monkeypatch.setattr(sim_bench, "warm_up", lambda: 0.01)
    monkeypatch.setattr(sim_bench, "bench_match", lambda: {
        "wall_s": (w := next(walls)), "realtime_factor": 1200.0 / w})
    out = bench.bench_match(rounds=5)
    assert out["wall_runs_s"] == [0.6, 0.2, 0.3, 0.4, 0.5]
    assert out["wall_s"] == 0.4 and out["realtime_factor"] == 3000.0
    assert out["warm_up_s"] == 0.01
