"""The compiled `mc-priority` kernel (gsscli/model/native/mc_priority_kernel.py) against the
numpy evaluation it replaced (tests/strategies/mc_priority_reference.py): the same
``Evaluation`` bit for bit and the same generator state, on hundreds of random views and
parameter sets, with counts that every edge case occurs; and its pairwise sum against
numpy's.

``GSSCLI_MC_KERNEL_UNDER_TEST=path/to/a/copy.py`` runs the comparisons with that copy
of the kernel source, compiled just in time (how the deliberate bugs were tried).
"""

from __future__ import annotations

import importlib.util
import os
from collections.abc import Callable, Iterator
from types import ModuleType, SimpleNamespace
from typing import Any

import numba
import numpy as np
import pytest

from gsscli.configs.models import Kick, KickTable, default_kick_table
from gsscli.model.native import kernels, mc_candidates_kernel, mc_priority_kernel
from gsscli.strategies import MCPriorityParams, MCPriorityStrategy, TeamContext, WorldView
from gsscli.strategies import mc_priority as mcp
from gsscli.strategies.mc_priority import FIRST_READING
from gsscli.strategies.mc_priority_record import Evaluation
from tests.strategies import mc_priority_reference as ref

PI = np.pi
UNDER_TEST = os.environ.get("GSSCLI_MC_KERNEL_UNDER_TEST")


def _load(path: str) -> ModuleType:
    spec = importlib.util.spec_from_file_location("_mc_kernel_under_test", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


# The kernel's helpers are called through Numba's JIT (the module, or the copy under test).
K = _load(UNDER_TEST) if UNDER_TEST else mc_priority_kernel


@pytest.fixture(scope="module")
def kernel_seam() -> Iterator[None]:
    """The shipped build, or (``GSSCLI_MC_KERNEL_UNDER_TEST``) a copy compiled just in time."""
    if UNDER_TEST is None:
        yield
        return
    mod = _load(UNDER_TEST)
    # compiled for the first call's types, as gsscli.model.native.build.jit_kernels does (an
    # EXPORTS signature would refuse the read-only inputs, the field vector among them)
    fn = numba.njit(error_model="numpy")(mod.mc_priority_rows)
    mp = pytest.MonkeyPatch()
    mp.setattr(mcp, "kernels", lambda: SimpleNamespace(
        mc_priority_rows=fn, mc_headings=kernels().mc_headings))
    yield
    mp.undo()


# ------------------------------------------------------------------ numpy's pairwise sum


def test_pairwise_sum_is_numpys_for_every_length_up_to_600() -> None:
    g = np.random.default_rng(0)
    for n in range(601):
        # Magnitudes over 30 decades: any other order of additions shows in the bits.
        a = g.standard_normal(n + 5) * 10.0 ** g.integers(-15, 16, n + 5)
        want = np.add.reduce(a[3:3 + n])
        got = 0.0 + K._pairwise(a, 3, n)
        assert np.float64(got).view(np.int64) == want.view(np.int64), n
        # The mean of a (C, N) block's rows, as evaluate() takes it.
        rows = a[:n].reshape(1, n) if n else np.zeros((1, 0))
        if n:
            mean = (0.0 + K._pairwise(a, 0, n)) / n
            assert np.float64(mean).view(np.int64) == rows.mean(axis=1)[0].view(np.int64), n


def test_pairwise_sum_keeps_numpys_signed_zeros() -> None:
    for n in (1, 7, 8, 9, 129, 300):
        a = np.full(n, -0.0)
        want = a.reshape(1, n).mean(axis=1)[0]
        got = (0.0 + K._pairwise(a, 0, n)) / n
        assert np.float64(got).view(np.int64) == want.view(np.int64), n


# ------------------------------------------------------------------ random situations


def _wild_kicks(g: np.random.Generator) -> KickTable:
    """A random kick table: long kicks (goals, outs), backward ones (own goals), tight ones."""
    rows = []
    for i in range(int(g.integers(1, 6))):
        rows.append(Kick(name=f"k{i}", mu_r=float(g.choice([0.01, 0.3, g.uniform(0.1, 7.0)])),
                         mu_theta_deg=float(g.choice([0.0, 180.0, g.uniform(-360, 360)])),
                         sigma_r=float(g.choice([1e-17, g.uniform(1e-9, 2.0)])),
                         sigma_theta_deg=float(g.choice([0.1, g.uniform(0.1, 60.0)]))))
    return KickTable(name="wild", source="test", kicks=rows)


def _team(g: np.random.Generator) -> TeamContext:
    return TeamContext(kicks=default_kick_table() if g.random() < 0.5 else _wild_kicks(g))


def _params(g: np.random.Generator) -> MCPriorityParams:
    base: dict[str, Any] = dict(FIRST_READING) if g.random() < 0.25 else {}
    n = int(g.choice([1, 2, 7, 8, 9, 17, 64, 127, 128, 129, 200, int(g.integers(1, 300))]))
    opts: dict[str, Any] = {
        "n_dir": int(g.integers(1, 20)), "n_samples": n,
        "pass_margin_s": float(g.choice([0.0, 0.5, g.uniform(0.0, 3.0)])),
        "aimed": bool(g.random() < 0.6), "lead_m": float(g.uniform(0.0, 2.0)),
        "intercept_radius_m": float(g.choice([0.0, 0.2, g.uniform(0.0, 1.5)])),
        "min_gain_m": None if g.random() < 0.3 else float(g.choice([0.0, 0.5, g.uniform(0, 3)])),
        "pass_ahead": bool(g.random() < 0.3),
        "rank_by": str(g.choice(["value", "probability"])),
        "receivers": str(g.choice(["field", "all"])),
        "clear_by": str(g.choice(["value", "line"])),
    }
    keep = {k: v for k, v in opts.items() if k not in base or g.random() < 0.3}
    return MCPriorityParams(**{**base, **keep})


def _poses(g: np.random.Generator, n: int, hl: float, hw: float) -> np.ndarray:
    return np.column_stack([g.uniform(-hl, hl, n), g.uniform(-hw, hw, n),
                            g.uniform(-2 * PI, 2 * PI, n)])


def _view(g: np.random.Generator, team: TeamContext) -> tuple[WorldView, bool]:
    hl, hw = team.model.geo.half_length, team.model.geo.half_width
    n_own, n_opp = int(g.integers(1, 6)), int(g.integers(0, 6))
    holder = int(g.integers(0, n_own))
    # The ball near the goals and lines as often as anywhere.
    bx = float(g.choice([g.uniform(-hl, hl), g.choice([-1, 1]) * g.uniform(hl - 0.6, hl)]))
    by = float(g.choice([g.uniform(-hw, hw), g.uniform(-0.5, 0.5), g.choice([-hw, hw])]))
    own, opp = _poses(g, n_own, hl, hw), _poses(g, n_opp, hl, hw)
    reach = team.robot.radius_m + team.field.ball_radius_m
    h = own[holder, 2]
    own[holder, :2] = bx - reach * np.cos(h), by - reach * np.sin(h)
    if n_opp and g.random() < 0.3:  # an opponent pressing the ball
        opp[0, :2] = np.array([bx, by]) + g.uniform(-0.3, 0.3, 2)
    active: dict[str, np.ndarray] = {}
    if g.random() < 0.3:
        on = g.random(n_own) < 0.7
        on[holder] = True
        active["own_active"] = on
        if n_opp:
            active["opponents_active"] = g.random(n_opp) < 0.7
    view = WorldView(ball=np.array([bx, by]), own=own, opponents=opp, holder=holder,
                     held_s=float(g.choice([0.0, g.uniform(0.0, 3.0)])), **active)
    return view, not view.all_active


def _assert_identical(got: Evaluation, want: Evaluation) -> None:
    for name in ("kick", "heading", "rotation", "prob", "finals", "value"):
        a, b = np.asarray(getattr(got, name)), np.asarray(getattr(want, name))
        assert a.shape == b.shape and a.dtype == b.dtype, name
        if a.dtype == np.float64:
            a, b = a.view(np.int64), b.view(np.int64)
        assert np.array_equal(a, b), name


def _compare(s: MCPriorityStrategy, view: WorldView, seed: int,
             stats: dict[str, int]) -> Evaluation:
    r_k, r_n = np.random.default_rng(seed), np.random.default_rng(seed)
    got = s.evaluate(view, r_k)
    want = ref.evaluate(s, view, r_n, stats)
    _assert_identical(got, want)
    assert r_k.bit_generator.state == r_n.bit_generator.state
    return want


def _cases(seed: int, count: int) -> Iterator[tuple[MCPriorityStrategy, WorldView, bool]]:
    g = np.random.default_rng(seed)
    for _ in range(count):
        team = _team(g)
        view, sent_off = _view(g, team)
        yield MCPriorityStrategy(team, _params(g)), view, sent_off


@pytest.mark.usefixtures("kernel_seam")
def test_the_kernel_is_the_numpy_evaluation_bit_for_bit_on_random_views() -> None:
    stats: dict[str, int] = {}
    seen = {"sent_off": 0, "no_opponents": 0, "radius_0": 0, "gain_none": 0,
            "first_reading": 0, "over_128": 0, "under_8": 0}
    for i, (s, view, sent_off) in enumerate(_cases(2024, 400)):
        _compare(s, view, i, stats)
        p = s.p
        seen["sent_off"] += sent_off
        seen["no_opponents"] += len(view.active_only().opponents) == 0
        seen["radius_0"] += p.intercept_radius_m == 0
        seen["gain_none"] += p.min_gain_m is None
        seen["first_reading"] += all(getattr(p, k) == v for k, v in FIRST_READING.items())
        seen["over_128"] += p.n_samples > 128
        seen["under_8"] += p.n_samples < 8
    for key in ("goal", "own_goal", "out", "unsafe", "pass", "self_pass"):
        assert stats[key] >= 200, (key, stats)
    for key, count in seen.items():
        assert count >= 10, (key, seen)


@pytest.mark.usefixtures("kernel_seam")
def test_the_kernel_is_the_numpy_evaluation_on_the_digest_views() -> None:
    from tests.strategies.test_mc_priority_samples import PARAMS, VIEWS

    stats: dict[str, int] = {}
    for view in VIEWS.values():
        for params in PARAMS.values():
            for radius in (0.0, 0.2, 0.6):
                s = MCPriorityStrategy(TeamContext(), MCPriorityParams(
                    **{**params, "intercept_radius_m": radius}))  # type: ignore[arg-type]
                _compare(s, view, 7, stats)
    assert stats["unsafe"] > 100 and stats["pass"] > 100 and stats["self_pass"] > 100


@pytest.mark.usefixtures("kernel_seam")
def test_ties_of_times_and_boundary_stops_are_the_numpy_ones() -> None:
    # Robots on a grid and the ball on it too, zero spreads: stop points at exact
    # distances, equal eq. 8 times of receivers and opponents (margin 0), stops on
    # the gain and clear lines.
    team = TeamContext(kicks=KickTable(name="grid", source="test", kicks=[
        Kick(name="a", mu_r=1.0, mu_theta_deg=0.0, sigma_r=1e-17, sigma_theta_deg=0.1),
        Kick(name="b", mu_r=0.5, mu_theta_deg=90.0, sigma_r=1e-17, sigma_theta_deg=0.1),
        Kick(name="c", mu_r=2.0, mu_theta_deg=180.0, sigma_r=1e-17, sigma_theta_deg=0.1)]))
    stats: dict[str, int] = {}
    reach = team.robot.radius_m + team.field.ball_radius_m
    for bx, by in ((0.0, 0.0), (-0.5, 0.0), (1.5, 0.0), (-1.4, 0.5)):
        own = np.array([[-2.5, 0.0, 0.0], [bx - reach, by, 0.0], [bx + 1.0, by + 1.0, PI],
                        [bx + 1.0, by - 1.0, PI]])
        opp = np.array([[bx + 1.0, by + 1.0, PI], [bx + 2.0, by, PI], [bx, by + 0.5, 0.0]])
        view = WorldView(ball=np.array([bx, by]), own=own, opponents=opp, holder=1)
        for margin in (0.0, 0.5):
            for gain in (None, 0.0, 1.0):
                s = MCPriorityStrategy(team, MCPriorityParams(
                    n_dir=4, n_samples=9, pass_margin_s=margin, min_gain_m=gain,
                    intercept_radius_m=0.0, aimed=False, receivers="all"))
                _compare(s, view, 3, stats)


def test_the_kernel_helpers_behind_the_safety_prefilter_match_the_reference() -> None:
    # _near_rolls / _clear_of of the reference, as the kernel computes them per candidate
    # and per roll (tests/strategies/test_mc_priority_samples.py tests the reference).
    g = np.random.default_rng(4)
    k = K
    near_fn = numba.njit(_near_and_clear_signature())(_near_and_clear(k))
    for _ in range(200):
        b0 = g.uniform(-2, 2, 2)
        robots = np.column_stack([b0 + g.uniform(-1.5, 1.5, (6, 2)), g.uniform(-PI, PI, 6)])
        radius = float(g.choice([0.05, 0.2, g.uniform(0.01, 1.0)]))
        ang = g.uniform(-PI, PI) + g.uniform(0, 0.8) * g.standard_normal((1, 20))
        r = np.maximum(g.uniform(0.1, 2.5) + 0.5 * g.standard_normal((1, 20)), 0.0)
        ends = b0 + np.stack([r[0] * np.cos(ang[0]), r[0] * np.sin(ang[0])], axis=-1)
        near = ref._near_rolls(b0, robots, radius, ang.min(axis=1), ang.max(axis=1),
                               r.max(axis=1))
        clear = ref._clear_of(ends, b0, robots, radius, np.repeat(near, 20, axis=1))
        got_near, got_clear = np.empty(6), np.empty(20)
        near_fn(b0, robots, radius, float(ang.min()), float(ang.max()), float(r.max()), ends,
                got_near, got_clear)
        np.testing.assert_array_equal(got_near != 0, near[:, 0])
        np.testing.assert_array_equal(got_clear != 0, clear)


def _near_and_clear_signature() -> str:
    return "void(f8[:], f8[:, :], f8, f8, f8, f8, f8[:, :], f8[:], f8[:])"


def _near_and_clear(k: ModuleType) -> Callable[..., None]:
    prepare, near_rolls, clear, o_near = (k._prepare_opponents, k._near_rolls, k._clear,
                                          k.O_NEAR)
    n_cols = mcp.N_OPP_COLS

    def run(b0: np.ndarray, robots: np.ndarray, radius: float, lo: float, hi: float,
            longest: float, ends: np.ndarray, near: np.ndarray, out: np.ndarray) -> None:
        ow = np.empty((robots.shape[0], n_cols))
        prepare(b0[0], b0[1], robots, radius, ow)
        near_rolls(ow, radius, lo, hi, longest)
        for i in range(robots.shape[0]):
            near[i] = ow[i, o_near]
        for j in range(ends.shape[0]):
            out[j] = 1.0 if clear(b0[0], b0[1], ends[j, 0], ends[j, 1], ow,
                                  radius * radius) else 0.0

    return run


def test_just_in_time_gives_the_bits_of_the_ahead_of_time_build(
        monkeypatch: pytest.MonkeyPatch) -> None:
    # compiled for the first call's types, as jit_kernels does (the inputs include read-only
    # arrays, which an EXPORTS signature would refuse; the ahead-of-time module takes them)
    jit = numba.njit(error_model="numpy")(mc_priority_kernel.mc_priority_rows)
    jit_headings = numba.njit(mc_candidates_kernel.EXPORTS["mc_headings"],
                              error_model="numpy")(mc_candidates_kernel.mc_headings)
    for i, (s, view, _) in enumerate(_cases(77, 60)):
        with monkeypatch.context() as mp:
            mp.setattr(mcp, "kernels", lambda: SimpleNamespace(mc_priority_rows=jit,
                                                               mc_headings=jit_headings))
            got = s.evaluate(view, np.random.default_rng(i))
        _assert_identical(got, s.evaluate(view, np.random.default_rng(i)))


def _tie_team() -> TeamContext:
    # Kick "tap": r clipped to 0 about half the time, so the ball stops exactly at b0.
    return TeamContext(kicks=KickTable(name="ties", source="test", kicks=[
        Kick(name="tap", mu_r=0.01, mu_theta_deg=0.0, sigma_r=2.0, sigma_theta_deg=30.0),
        Kick(name="back-tap", mu_r=0.01, mu_theta_deg=180.0, sigma_r=2.0, sigma_theta_deg=10.0),
        Kick(name="forward", mu_r=1.5, mu_theta_deg=0.0, sigma_r=0.3, sigma_theta_deg=10.0)]))


@pytest.mark.usefixtures("kernel_seam")
def test_exact_ties_are_decided_as_numpy_decides_them() -> None:
    team = _tie_team()
    hl, reach = team.model.geo.half_length, team.robot.radius_m + team.field.ball_radius_m
    stats: dict[str, int] = {}
    own = np.array([[-2.5, 0.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.5, PI], [0.3, -1.0, 1.0]])

    def run(ball: tuple[float, float], opp: np.ndarray, seed: int = 11,
            **params: Any) -> Evaluation:
        o = own.copy()
        o[1, :2] = ball[0] - reach, ball[1]
        view = WorldView(ball=np.array(ball), own=o, opponents=opp, holder=1)
        s = MCPriorityStrategy(team, MCPriorityParams(**{  # type: ignore[arg-type]
            "n_dir": 1, "aimed": False, "n_samples": 64, **params}))
        return _compare(s, view, seed, stats)

    # A stop on the clear line x = −L/6 (and on the gain line, min_gain 0): r = 0.
    clear_x = -hl / 3.0
    ev = run((clear_x, 0.3), np.array([[2.0, 1.0, PI]]), min_gain_m=0.0)
    assert (ev.finals[..., 0] == clear_x).sum() > 20
    # An opponent exactly at the intercept radius of a roll of length 0 (0.25² = 0.0625
    # exactly), slower than the kicker to the ball: safe, so a self-pass (margin 0).
    ev = run((0.5, 0.25), np.array([[0.75, 0.25, PI]]), intercept_radius_m=0.25,
             min_gain_m=0.0, pass_margin_s=0.0)
    assert (ev.finals[..., 0] == 0.5).sum() > 20 and ev.prob[:, 2].max() > 0.2
    # A ball at x = −0.0 stopping there (r = 0, kicked backwards: cos < 0) on every
    # sample of a candidate: the values are −0.0, numpy's mean is +0.0 (initial 0.0).
    zero_rows = 0
    for seed in range(30):
        ev = run((-0.0, 0.0), np.zeros((0, 3)), seed, n_samples=1 + seed % 3)
        fx = ev.finals[..., 0]
        zero_rows += int(((fx == 0) & np.signbit(fx)).all(axis=1).sum())
    assert zero_rows > 5
    # Opponents on the receivers' poses and on the kicker's post-kick pose (heading 0):
    # every pass and self-pass is decided by t_rec + 0 <= t_opp with equal times.
    mates = own[[0, 2, 3]]
    ev = run((0.0, 0.0), np.vstack([mates, [[-reach, 0.0, 0.0]]]), receivers="all",
             pass_margin_s=0.0, intercept_radius_m=0.0, min_gain_m=None)
    assert ev.prob[:, 1].sum() > 0 and ev.prob[:, 2].sum() > 0


def test_the_draws_and_their_arcs_are_numpys() -> None:
    draw = K._draw

    @numba.njit
    def run(z: np.ndarray, kicks: np.ndarray, kick: np.ndarray, heading: np.ndarray,
            r: np.ndarray, a: np.ndarray, arcs: np.ndarray) -> None:  # pragma: no cover
        work = np.empty((3, z.shape[1]))
        for j in range(z.shape[0]):
            arcs[j, 0], arcs[j, 1], arcs[j, 2] = draw(z, j, kicks, kick[j], heading[j], work)
            r[j], a[j] = work[0], work[1]

    g = np.random.default_rng(8)
    for n in (1, 2, 3, 8, 65):
        ka = _tie_team().kick_arrays if n % 2 else TeamContext().kick_arrays
        c = 30
        kick = g.integers(0, len(ka.mu_r), c)
        heading = g.uniform(-PI, PI, c)
        z = g.standard_normal((c, n, 2))
        rows = np.stack([ka.mu_r, ka.sigma_r, ka.mu_theta, ka.sigma_theta])
        r, a, arcs = np.empty((c, n)), np.empty((c, n)), np.empty((c, 3))
        run(z, rows, kick, heading, r, a, arcs)
        want_r = ka.sigma_r[kick, None] * z[..., 0]
        want_r += ka.mu_r[kick, None]
        np.maximum(want_r, 0.0, out=want_r)
        want_a = ka.sigma_theta[kick, None] * z[..., 1]
        want_a += (heading + ka.mu_theta[kick])[:, None]
        want = np.column_stack([want_a.min(axis=1), want_a.max(axis=1), want_r.max(axis=1)])
        for got, exp in ((r, want_r), (a, want_a), (arcs, want)):
            assert np.array_equal(got.view(np.int64), exp.view(np.int64)), n


class _FixedDraws:
    """A stand-in generator whose one ``standard_normal`` call returns given draws."""

    def __init__(self, fill0: float, g: np.random.Generator) -> None:
        self.fill0, self.g = fill0, g

    def standard_normal(self, shape: tuple[int, int, int]) -> np.ndarray:
        z = self.g.standard_normal(shape)
        z[..., 0] = self.fill0
        return z


@pytest.mark.usefixtures("kernel_seam")
def test_rolls_of_length_zero_from_minus_zero_give_numpys_plus_zero_means() -> None:
    # Every r clipped to 0 (z0 = −10) from b0 x = −0.0, kicked backwards (cos < 0): every
    # stop x is −0.0, and numpy's mean adds them to its initial +0.0.
    team = _tie_team()
    own = np.array([[-2.5, 0.0, 0.0], [-0.1, 0.0, 0.0], [1.0, 0.5, PI]])
    view = WorldView(ball=np.array([-0.0, 0.0]), own=own, opponents=np.array([[1.0, 1.0, 0]]),
                     holder=1)
    for n in (1, 8, 9, 64, 129, 300):
        s = MCPriorityStrategy(team, MCPriorityParams(n_dir=1, aimed=False, n_samples=n))
        got = s.evaluate(view, _FixedDraws(-10.0, np.random.default_rng(n)))  # type: ignore[arg-type]
        want = ref.evaluate(s, view, _FixedDraws(-10.0, np.random.default_rng(n)))  # type: ignore[arg-type]
        _assert_identical(got, want)
        back = want.kick == 1
        assert np.signbit(want.finals[back, :, 0]).all() and not np.signbit(want.value[back]).any()


def test_step_1_is_the_numpy_code_for_every_holder_the_goalkeeper_and_none() -> None:
    # Holder −1 is what active_only() gives when the holder itself is sent off.
    own = np.array([[-2.5, 0.0, 0.0], [0.0, 0.0, 0.3], [1.0, 0.5, PI], [0.3, -1.0, 1.0]])
    for params in (MCPriorityParams(), MCPriorityParams(aimed=False, n_dir=5),
                   MCPriorityParams(lead_m=1.5, receivers="all")):
        s = MCPriorityStrategy(TeamContext(), params)
        for holder in (-1, 0, 1, 3):
            for held in (0.0, 2.9, 10.0):  # all in time, some, none
                view = WorldView(ball=np.array([0.1, -0.2]), own=own, holder=holder,
                                 opponents=np.array([[1.0, 1.0, 0.0]]), held_s=held)
                for got, want in zip(s.candidates(view), ref.candidates(s, view), strict=True):
                    assert got.dtype == want.dtype and got.tobytes() == want.tobytes()
