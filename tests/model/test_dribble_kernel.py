"""The compiled kick_choice kernel (gsscli/model/native/dribble_kernel.py) against the numpy
kick_per_point (eqs. 19–20): bit for bit, on random situations with opponents on the kick
paths and on hand-built edge cases."""

from __future__ import annotations

import dataclasses
import importlib.util
from collections.abc import Callable
from pathlib import Path
from types import ModuleType
from typing import Any

import numba
import numpy as np
import pytest

from gsscli.configs.models import ModelParams, default_kick_table
from gsscli.model import libm
from gsscli.model.dribble import KickArrays, KickChoice
from gsscli.model.geometry import norm2, wrap
from gsscli.model.native import dribble_cones as cones
from gsscli.model.native import kernels
from gsscli.model.scoring import ModelContext
from tests.model.dribble_reference import (
    _avoid_obstacles,
    _block_cosines,
    _first_free_offset,
    _Targets,
    dribble_time,
    kick_per_point,
)

KERNEL = (Path(__file__).resolve().parents[2] / "gsscli" / "model" / "native"
          / "dribble_kernel.py")
KICKS = KickArrays.from_table(default_kick_table())


def _load_module() -> ModuleType:
    spec = importlib.util.spec_from_file_location("_dribble_kernel_under_test", KERNEL)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.fixture(scope="module")
def kernel() -> Callable[..., None]:
    # The shipped build (ahead of time; tests/model/test_native.py: the JIT's bits too).
    compiled: Callable[..., None] = kernels().kick_choice
    return compiled


def _kicks(mu_r: list[float], mu_theta: list[float]) -> KickArrays:
    n = len(mu_r)
    return KickArrays(names=tuple(f"k{i}" for i in range(n)), mu_r=np.array(mu_r, float),
                      mu_theta=np.array(mu_theta, float), sigma_r=np.full(n, 0.1),
                      sigma_theta=np.full(n, 0.1))


def _run(kernel: Callable[..., None], ctx: ModelContext, params: ModelParams,
         kicks: KickArrays, b0: np.ndarray, theta0: float, points: np.ndarray,
         opp: np.ndarray) -> KickChoice:
    n = len(points)
    out = KickChoice(kick=np.full(n, -7, dtype=np.int64), dribble_time=np.full(n, -7.0),
                     axis=np.full(n, -7.0), spot=np.full((n, 2), -7.0),
                     rotation=np.full(n, -7.0))
    consts = np.array([ctx.v_dribble, ctx.omega, params.block_radius_m,
                       params.avoid_step_deg, params.avoid_max_deg])
    kernel(points, b0, float(theta0), opp, kicks.mu_r, kicks.mu_theta, consts,
           out.kick, out.dribble_time, out.axis, out.spot, out.rotation)
    return out


def _assert_identical(got: KickChoice, want: KickChoice) -> None:
    np.testing.assert_array_equal(got.kick, want.kick)
    for name in ("dribble_time", "axis", "spot", "rotation"):
        g, w = getattr(got, name), getattr(want, name)
        assert g.shape == w.shape, name
        assert np.array_equal(g, w, equal_nan=True), name
        np.testing.assert_array_equal(g.view(np.int64), w.view(np.int64), err_msg=name)


def _check(kernel: Callable[..., None], ctx: ModelContext, params: ModelParams,
           kicks: KickArrays, b0: Any, theta0: float, points: Any, opp: Any) -> KickChoice:
    """Both implementations on one situation; the numpy result, once they agree."""
    b0 = np.asarray(b0, dtype=np.float64)
    points = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    opp = np.asarray(opp, dtype=np.float64).reshape(-1, 3)
    want = kick_per_point(ctx, params, kicks, b0, theta0, points, opp)
    _assert_identical(_run(kernel, ctx, params, kicks, b0, theta0, points, opp), want)
    return want


# ---------------------------------------------------------------- random situations


def _random_kicks(rng: np.random.Generator) -> KickArrays:
    n = int(rng.integers(1, 7))
    mu_r = rng.uniform(0.2, 4.0, n)
    mu_theta = rng.choice([0.0, np.pi / 2, -np.pi / 2, np.pi], n)
    mu_theta = np.where(rng.random(n) < 0.5, rng.uniform(-np.pi, np.pi, n), mu_theta)
    if n > 1 and rng.random() < 0.4:  # a duplicated row: exact ties of t_d (eq. 19)
        i, j = rng.choice(n, 2, replace=False)
        mu_r[j], mu_theta[j] = mu_r[i], mu_theta[i]
    return _kicks(list(mu_r), list(mu_theta))


def _random_params(rng: np.random.Generator) -> ModelParams:
    radius = 0.0 if rng.random() < 0.05 else float(rng.choice([0.15, rng.uniform(0.02, 0.8)]))
    step = float(rng.choice([0.5, 0.7, 1.3, 3.3, 5.0, 9.9, 15.0, 45.0, 90.0,
                             rng.uniform(0.5, 90.0)]))
    # Often a multiple of the step computed in floating point (m·δ / δ may fall an ulp
    # short of m: the 1e-9 in n_steps), sometimes anything, sometimes 0.
    u = rng.random()
    if u < 0.5:
        top = min(float(rng.integers(0, int(180 // step) + 1)) * step, 180.0)
    elif u < 0.9:
        top = float(rng.uniform(0.0, 180.0))
    else:
        top = float(rng.choice([0.0, 180.0]))
    return ModelParams(block_radius_m=radius, avoid_step_deg=step, avoid_max_deg=top)


def _random_points(rng: np.random.Generator, b0: np.ndarray, r_max: float) -> np.ndarray:
    n_r, n_t = int(rng.integers(1, 13)), int(rng.integers(1, 25))
    radii = r_max * np.arange(1, n_r + 1) / n_r
    h = 2.0 * np.pi * np.arange(n_t) / n_t
    grid = np.stack([b0[0] + radii[:, None] * np.cos(h), b0[1] + radii[:, None] * np.sin(h)],
                    axis=-1).reshape(-1, 2)
    loose = b0 + rng.uniform(-r_max, r_max, (int(rng.integers(0, 40)), 2))
    return np.concatenate([grid, loose, b0[None, :]])  # b0 itself: atan2(0, 0), d_m = 0


def _random_opponents(rng: np.random.Generator, b0: np.ndarray, points: np.ndarray,
                      kicks: KickArrays, radius: float) -> np.ndarray:
    """Opponents near the kick paths (blocking and detours), some on points, some anywhere."""
    n = int(rng.choice([0, 1, 2, 3, 4, 6, 9]))
    opp = np.empty((n, 3))
    opp[:, 2] = rng.uniform(-np.pi, np.pi, n)
    for o in range(n):
        p = points[rng.integers(len(points))]
        u = rng.random()
        if u < 0.6:  # on or beside the straight path of some kick, back towards b0
            back = b0 - p
            d = np.hypot(*back)
            unit = back / d if d > 0 else np.array([1.0, 0.0])
            along = rng.uniform(0.0, 1.2) * float(rng.choice(kicks.mu_r))
            side = rng.normal(0.0, max(radius, 0.05) * 1.5)
            opp[o, :2] = p + along * unit + side * np.array([-unit[1], unit[0]])
        elif u < 0.7:  # standing on a point: every axis of it blocked
            opp[o, :2] = p
        else:
            opp[o, :2] = b0 + rng.uniform(-4.0, 4.0, 2)
    return opp


def _random_situation(rng: np.random.Generator, ctx: ModelContext) -> tuple[Any, ...]:
    ctx = dataclasses.replace(ctx, v_dribble=float(rng.uniform(0.2, 2.0)),
                              omega=float(rng.uniform(0.5, 8.0)))
    kicks = KICKS if rng.random() < 0.3 else _random_kicks(rng)
    params = _random_params(rng)
    b0 = rng.uniform(-4.0, 4.0, 2)
    theta0 = float(rng.choice([0.0, np.pi, -np.pi, 7.0, rng.uniform(-np.pi, np.pi)]))
    points = _random_points(rng, b0, float(kicks.mu_r.max()) + rng.uniform(0.0, 3.0))
    opp = _random_opponents(rng, b0, points, kicks, params.block_radius_m)
    return ctx, params, kicks, b0, theta0, points, opp


def _tally(counts: dict[str, int], sit: tuple[Any, ...], c: KickChoice) -> None:
    """Count the cases the random situations reach (so that the test shows it tests them)."""
    ctx, params, kicks, b0, theta0, points, opp = sit
    base = libm.arctan2(points[:, 1] - b0[1], points[:, 0] - b0[0])
    off = np.rint((c.axis - base) / np.radians(params.avoid_step_deg))
    counts["points"] += len(points)
    counts["no kick"] += int(np.sum(c.kick < 0))
    counts["axis NaN"] += int(np.sum(np.isnan(c.axis)))
    counts["detour +"] += int(np.sum(off > 0))
    counts["detour -"] += int(np.sum(off < 0))
    counts["ties of t_d"] += int(np.sum(np.sum(
        _t_straight(ctx, kicks, b0, theta0, points) == c.dribble_time[:, None], axis=1) > 1))
    if not (len(opp) and params.block_radius_m > 0):
        return
    rho = norm2(opp[:, 0:1] - points[None, :, 0], opp[:, 1:2] - points[None, :, 1])
    hopeless = np.any(rho <= params.block_radius_m, axis=0)
    t_straight = _t_straight(ctx, kicks, b0, theta0, points)
    d_m = norm2(points[:, 0] - b0[0], points[:, 1] - b0[1])
    found = _avoid_obstacles(ctx, params, kicks, theta0, _Targets(b0, points, base, d_m),
                             opp, t_straight)
    if found is None:
        return
    blocked = found.blocked
    lower = np.abs(d_m[:, None] - kicks.mu_r[None, :]) / ctx.v_dribble
    best_free = np.where(blocked, np.inf, t_straight).min(axis=1)
    counts["blocked"] += int(blocked.sum())
    counts["hopeless"] += int(np.sum(blocked & hopeless[:, None]))
    counts["pruned"] += int(np.sum(blocked & ~hopeless[:, None]
                                   & ~(lower < best_free[:, None])))


def _t_straight(ctx: ModelContext, kicks: KickArrays, b0: np.ndarray, theta0: float,
                points: np.ndarray) -> np.ndarray:
    """Straight-axis t_d, (P, K), as kick_per_point computes it."""
    rel = points - b0
    base = libm.arctan2(rel[:, 1], rel[:, 0])
    rot = wrap(base - kicks.mu_theta[:, None] - theta0)
    t: np.ndarray = dribble_time(ctx, np.abs(norm2(rel[:, 0], rel[:, 1])
                                             - kicks.mu_r[:, None]), rot).T
    return t


def test_random_situations_are_bit_identical(kernel: Callable[..., None],
                                             ctx: ModelContext) -> None:
    rng = np.random.default_rng(20240519)
    counts = dict.fromkeys(("points", "no kick", "axis NaN", "detour +", "detour -",
                            "ties of t_d", "blocked", "hopeless", "pruned"), 0)
    for _ in range(400):
        sit = _random_situation(rng, ctx)
        _tally(counts, sit, _check(kernel, *sit))
    # Every case of the brief is reached many times over.
    for name, n in counts.items():
        assert n >= 50, (name, counts)


def test_the_default_decision_grid_is_bit_identical(kernel: Callable[..., None],
                                                    ctx: ModelContext) -> None:
    from gsscli.model.decision import polar_grid

    rng = np.random.default_rng(7)
    params = ModelParams()
    for _ in range(20):
        b0 = rng.uniform(-3.0, 3.0, 2)
        _, _, pts = polar_grid(b0, float(KICKS.mu_r.max()) + 1.5, params.grid_radii,
                               params.grid_headings)
        opp = np.column_stack([b0 + rng.uniform(-2.5, 2.5, (4, 2)), np.zeros(4)])
        _check(kernel, ctx, params, KICKS, b0, float(rng.uniform(-np.pi, np.pi)),
               pts.reshape(-1, 2), opp)


# ---------------------------------------------------------------- edge cases


def _two_kicks_ctx(ctx: ModelContext) -> ModelContext:
    return dataclasses.replace(ctx, v_dribble=1.0, omega=2.0)


POINTS = np.array([[2.0, 0.0], [0.0, 2.0], [-1.5, -1.0], [3.0, 0.5], [0.0, 0.0]])
ON_PATHS = np.array([[1.0, 0.0, 0.0], [0.05, 1.2, 0.0], [-0.7, -0.5, 1.0]])


def test_no_opponents(kernel: Callable[..., None], ctx: ModelContext) -> None:
    c = _check(kernel, ctx, ModelParams(), KICKS, [0.0, 0.0], 0.4, POINTS, np.empty((0, 3)))
    assert np.all(c.kick >= 0)
    np.testing.assert_array_equal(c.axis, libm.arctan2(POINTS[:, 1], POINTS[:, 0]))


def test_zero_block_radius_ignores_the_opponents(kernel: Callable[..., None],
                                                 ctx: ModelContext) -> None:
    params = ModelParams(block_radius_m=0.0)
    c = _check(kernel, ctx, params, KICKS, [0.0, 0.0], 0.4, POINTS, ON_PATHS)
    free = _check(kernel, ctx, params, KICKS, [0.0, 0.0], 0.4, POINTS, np.empty((0, 3)))
    _assert_identical(c, free)
    # ... which the default radius does not.
    blocked = _check(kernel, ctx, ModelParams(), KICKS, [0.0, 0.0], 0.4, POINTS, ON_PATHS)
    assert not np.array_equal(blocked.axis, free.axis, equal_nan=True)


def test_nothing_blocked(kernel: Callable[..., None], ctx: ModelContext) -> None:
    far = np.array([[-3.0, 2.5, 0.0], [-2.0, -2.8, 0.0]])
    c = _check(kernel, ctx, ModelParams(), KICKS, [0.0, 0.0], -0.2, POINTS, far)
    np.testing.assert_array_equal(c.axis, libm.arctan2(POINTS[:, 1], POINTS[:, 0]))


@pytest.mark.parametrize("step, top", [(5.0, 90.0), (90.0, 180.0), (45.0, 180.0)])
def test_an_opponent_on_the_point_leaves_it_no_kick(kernel: Callable[..., None],
                                                    ctx: ModelContext, step: float,
                                                    top: float) -> None:
    # One opponent on (2, 0); one at exactly R = 0.25 from (0, 2) (ρ ≤ R), on its path.
    # With δ = 90° the cone of "every axis" leaves base + 180° open: only the
    # hopeless rule says no.
    params = ModelParams(block_radius_m=0.25, avoid_step_deg=step, avoid_max_deg=top)
    points = np.array([[2.0, 0.0], [0.0, 2.0], [1.0, 1.0]])
    opp = np.array([[2.0, 0.0, 0.0], [0.0, 1.75, 0.0]])
    c = _check(kernel, ctx, params, KICKS, [0.0, 0.0], 0.0, points, opp)
    np.testing.assert_array_equal(c.kick[:2], [-1, -1])
    assert np.all(np.isinf(c.dribble_time[:2])) and np.all(np.isnan(c.axis[:2]))
    assert np.all(np.isnan(c.spot[:2])) and np.all(np.isfinite(c.rotation[:2]))
    assert c.kick[2] >= 0


def test_a_symmetric_block_detours_on_the_plus_side(kernel: Callable[..., None],
                                                    ctx: ModelContext) -> None:
    # The opponent right on the straight path: the ± sides are equally near, + wins.
    params = ModelParams(avoid_step_deg=5.0)
    c = _check(kernel, ctx, params, _kicks([1.8], [0.0]), [0.0, 0.0], 0.0, [[2.0, 0.0]],
               [[1.0, 0.0, 0.0]])
    k = c.axis[0] / np.radians(5.0)
    assert c.kick[0] == 0 and k > 0 and np.isclose(k, np.rint(k))


@pytest.mark.parametrize("side", [1.0, -1.0])
def test_the_nearer_side_wins(kernel: Callable[..., None], ctx: ModelContext,
                              side: float) -> None:
    # The opponent a little to one side of the path: the path goes round the other side
    # (axis α > 0 puts the spot p − μ(cos α, sin α) below the x axis).
    params = ModelParams(avoid_step_deg=2.0)
    c = _check(kernel, ctx, params, _kicks([1.8], [0.0]), [0.0, 0.0], 0.0, [[2.0, 0.0]],
               [[1.0, 0.08 * side, 0.0]])
    assert c.kick[0] == 0 and np.sign(c.axis[0]) == side


def test_no_free_axis_within_the_limit(kernel: Callable[..., None], ctx: ModelContext) -> None:
    # avoid_max_deg = 0: no offsets at all; and a ring of opponents round the point.
    pts = [[2.0, 0.0]]
    one = [[1.0, 0.0, 0.0]]
    none = _check(kernel, ctx, ModelParams(avoid_max_deg=0.0), _kicks([1.8], [0.0]),
                  [0.0, 0.0], 0.0, pts, one)
    assert none.kick[0] == -1 and np.isinf(none.dribble_time[0]) and np.isnan(none.axis[0])
    h = np.linspace(0.0, 2.0 * np.pi, 24, endpoint=False)
    ring = np.column_stack([2.0 + 0.5 * np.cos(h), 0.5 * np.sin(h), np.zeros(24)])
    walled = _check(kernel, ctx, ModelParams(block_radius_m=0.2), _kicks([1.8], [0.0]),
                    [0.0, 0.0], 0.0, pts, ring)
    assert walled.kick[0] == -1
    # Just inside the limit (m·δ computed in floating point falls an ulp short of m·δ/δ).
    for step, m in [(0.7, 3), (3.3, 6), (9.9, 7), (1.1, 15)]:
        _check(kernel, ctx, ModelParams(avoid_step_deg=step, avoid_max_deg=m * step),
               _kicks([1.8, 1.0, 0.5], [0.0, 0.3, -0.2]), [0.0, 0.0], 0.0,
               [[2.0, 0.0], [2.0, 0.1], [1.5, -0.05]], [[1.0, 0.0, 0.0], [1.0, 0.12, 0.0]])


def test_a_detour_at_the_last_offset(kernel: Callable[..., None], ctx: ModelContext) -> None:
    # δ = 0.7°, the limit 3δ = 2.0999999999999996° (3δ/δ = 2.9999999999999996): the
    # opponent 1 m behind p on its path, R = 0.03 m, blocks the axes within asin(0.03) =
    # 1.72° (offsets ±1 and ±2); +3 is free and within the limit (the 1e-9 of n_steps).
    params = ModelParams(block_radius_m=0.03, avoid_step_deg=0.7, avoid_max_deg=3 * 0.7)
    assert params.avoid_max_deg / params.avoid_step_deg < 3
    c = _check(kernel, ctx, params, _kicks([1.8], [0.0]), [0.0, 0.0], 0.0, [[2.0, 0.0]],
               [[1.0, 0.0, 0.0]])
    assert c.kick[0] == 0 and c.axis[0] == 0.0 + 3 * np.radians(0.7)


def test_points_at_b0(kernel: Callable[..., None], ctx: ModelContext) -> None:
    # At b0 the straight axis is atan2(0, 0) = 0 and d_m = 0; an opponent 0.6 m behind
    # blocks the longer kicks' paths there, which detour.
    b0 = np.array([0.3, -0.4])
    c = _check(kernel, ctx, ModelParams(), KICKS, b0, 1.0, [b0, b0, [1.0, 1.0]],
               [[0.3 - 0.6, -0.4, 0.0], [1.0, 0.6, 0.0]])
    free = _check(kernel, ctx, ModelParams(), KICKS, b0, 1.0, [b0], np.empty((0, 3)))
    assert free.axis[0] == 0.0
    k = c.axis[0] / np.radians(5.0)
    assert c.kick[0] >= 0 and k != 0 and np.isclose(k, np.rint(k))


def test_no_points(kernel: Callable[..., None], ctx: ModelContext) -> None:
    c = _check(kernel, ctx, ModelParams(), KICKS, [0.0, 0.0], 0.0, np.empty((0, 2)), ON_PATHS)
    assert c.kick.shape == (0,) and c.spot.shape == (0, 2)


def test_the_first_kick_wins_a_tie(kernel: Callable[..., None], ctx: ModelContext) -> None:
    # Rows 1 and 2 the same kick, row 0 slower: l(p) = 1, never 2 (as np.argmin).
    kicks = _kicks([3.0, 1.0, 1.0], [2.0, 0.0, 0.0])
    c = _check(kernel, ctx, ModelParams(), kicks, [0.0, 0.0], 0.0,
               [[1.0, 0.0], [2.0, 0.1], [0.0, 1.5]], np.empty((0, 3)))
    np.testing.assert_array_equal(c.kick, [1, 1, 1])
    # The same with the axes blocked, so that both are detours.
    d = _check(kernel, ctx, ModelParams(), kicks, [0.0, 0.0], 0.0, [[2.0, 0.0]],
               [[1.5, 0.0, 0.0]])
    assert d.kick[0] == 1 and d.axis[0] != 0.0


def test_the_pruning_decides_a_tie(kernel: Callable[..., None], ctx: ModelContext) -> None:
    # p = b0 = 0: kick 0 (μ_r 1, blocked by the opponent at 0.8 m) could walk to its spot
    # 30° off in exactly |d_m − μ_r| / v_D = 1 s without turning (μ_θ = δ); kick 1 (free)
    # takes 0.5 s + 1 rad / 2 rad/s = 1 s too. Its lower bound 1 s is not below the best
    # free t_d, so kick 0 is never searched and kick 1 is l(p); searched, kick 0 would
    # win the tie.
    ctx = _two_kicks_ctx(ctx)
    step = 30.0
    kicks = _kicks([1.0, 0.5], [float(np.radians(step)), 1.0])
    c = _check(kernel, ctx, ModelParams(avoid_step_deg=step), kicks, [0.0, 0.0], 0.0,
               [[0.0, 0.0]], [[-0.8, 0.0, 0.0]])
    assert c.kick[0] == 1 and c.dribble_time[0] == 1.0
    # The detour it skipped: on the axis 30°, exactly 1 s.
    mu, a = 1.0, 0.0 + 1 * np.radians(step)
    walk = np.sqrt((0.0 - mu * libm.cos(a)) ** 2 + (0.0 - mu * libm.sin(a)) ** 2)
    assert walk / ctx.v_dribble == 1.0


def test_the_kernel_writes_only_its_outputs(kernel: Callable[..., None],
                                            ctx: ModelContext) -> None:
    rng = np.random.default_rng(3)
    points = rng.uniform(-2.0, 2.0, (60, 2))
    opp = np.array([[0.8, 0.2, 0.0], [-0.5, -0.9, 1.0]])
    args = [points, np.zeros(2), opp, KICKS.mu_r, KICKS.mu_theta]
    before = [a.copy() for a in args]
    _run(kernel, ctx, ModelParams(), KICKS, np.zeros(2), 0.3, points, opp)
    for a, b in zip(args, before, strict=True):
        np.testing.assert_array_equal(a, b)


def test_exports_name_the_entry_point() -> None:
    mod = _load_module()
    assert set(mod.EXPORTS) == {"kick_choice"}
    assert not isinstance(mod.kick_choice, numba.core.registry.CPUDispatcher)


def test_an_opponent_touching_the_point_from_beyond_blocks_nothing(
        kernel: Callable[..., None], ctx: ModelContext) -> None:
    # At exactly R beyond p, on the line b0 → p: the disc touches p (ρ = R) but not the
    # kick path (along + reach = 0 is not > 0), so nothing is blocked there.
    params = ModelParams(block_radius_m=0.25)
    c = _check(kernel, ctx, params, KICKS, [0.0, 0.0], 0.0, [[2.0, 0.0]], [[2.25, 0.0, 0.0]])
    assert c.kick[0] >= 0 and c.axis[0] == 0.0


def test_a_kick_reaching_exactly_to_the_first_contact_is_free(
        kernel: Callable[..., None], ctx: ModelContext) -> None:
    # The opponent 1 m behind p on its path, R = 0.25: the first contact is at 0.75 m,
    # so μ_r = 0.75 is free (blocked iff μ_r > it) and μ_r = 0.7500000000000001 is not.
    params = ModelParams(block_radius_m=0.25)
    kicks = _kicks([0.75, np.nextafter(0.75, 1.0)], [0.0, 0.0])
    c = _check(kernel, ctx, params, kicks, [0.0, 0.0], 0.0, [[2.0, 0.0]], [[1.0, 0.0, 0.0]])
    assert c.kick[0] == 0 and c.axis[0] == 0.0
    d = _check(kernel, ctx, params, _kicks([float(np.nextafter(0.75, 1.0))], [0.0]),
               [0.0, 0.0], 0.0, [[2.0, 0.0]], [[1.0, 0.0, 0.0]])
    assert d.axis[0] != 0.0


def test_nan_propagates_through_eq_19_as_np_minimum(kernel: Callable[..., None],
                                                    ctx: ModelContext) -> None:
    # A NaN t_d makes t_best NaN (np.minimum), so no kick (−1), whatever comes after it;
    # a NaN best free t_d prunes every search. NaN points: NaN everywhere.
    kicks = _kicks([1.0, float("nan"), 0.5], [0.0, 0.0, 0.3])
    pts = [[2.0, 0.0], [0.0, 1.0], [np.nan, 1.0]]
    c = _check(kernel, ctx, ModelParams(), kicks, [0.0, 0.0], 0.0, pts, np.empty((0, 3)))
    np.testing.assert_array_equal(c.kick, [-1, -1, -1])
    assert np.all(np.isnan(c.dribble_time))
    _check(kernel, ctx, ModelParams(), kicks, [0.0, 0.0], 0.0, pts, ON_PATHS)


def test_wrap_at_its_rounding_boundaries(kernel: Callable[..., None],
                                         ctx: ModelContext) -> None:
    # For these angles floor((π − a)·(1/2π)) and floor((π − a)/2π) differ: the kernel must
    # multiply, as geometry.wrap_into does. An unwrapped heading θ0 puts them into Δθ.
    mod = _load_module()
    a = np.array([-65.97344572538564, -78.53981633974482, -91.10618695410399,
                  185.3539665617978, 298.45130209103036, np.pi, -np.pi, 0.0, 7.0])
    got = np.array([mod._wrap(float(x)) for x in a])
    np.testing.assert_array_equal(got.view(np.int64), wrap(a).view(np.int64))
    for theta0 in a[:5]:
        _check(kernel, ctx, ModelParams(), _kicks([1.0, 2.0], [0.0, 0.5]), [0.0, 0.0],
               -float(theta0), [[2.0, 0.0], [1.0, 0.0]], [[1.0, 0.0, 0.0]])


def test_block_cosine_helper_is_bit_identical() -> None:
    rng = np.random.default_rng(11)
    n = 20000
    radius = rng.uniform(0.01, 1.0, n)
    rho = radius * rng.uniform(0.0, 6.0, n)
    rho[:50] = radius[:50]  # ρ = R
    mu = rng.uniform(0.05, 5.0, n)
    want = np.array([_block_cosines(rho[i:i + 1], mu[i:i + 1], float(radius[i]))[0]
                     for i in range(n)])
    got = np.array([cones._block_cosine(rho[i], mu[i], radius[i]) for i in range(n)])
    np.testing.assert_array_equal(got.view(np.int64), want.view(np.int64))


def test_first_free_offset_helper_matches_the_numpy_walk() -> None:
    # Many opponents' cones round one straight axis at a time: the walk over the runs,
    # the ± order and the limit, against the numpy reference's _first_free_offset. Each
    # point is searched for several kicks in turn, as the kernel does, with lengths
    # repeated and beyond the opponents' tangents: _runs keeps an opponent's run while
    # its min(μ, √(ρ² − R²)) is the last kick's, and computes its cone's centre once.
    walk, prepare = cones._first_free_offset, cones._prepare_cones
    n_mu = 4

    @numba.njit
    def offsets(base: np.ndarray, qx: np.ndarray, qy: np.ndarray, rho: np.ndarray,
                mu: np.ndarray, radius: float, step: float, n_steps: int) -> np.ndarray:
        n_o = qx.shape[0]
        out = np.empty(mu.shape, dtype=np.int64)
        ov = np.empty((cones.N_OV, n_o))
        runs = np.empty((2, n_o), dtype=np.int64)
        for j in range(len(base)):
            ov[0], ov[1], ov[2] = qx[:, j], qy[:, j], rho[:, j]  # rows QX, QY, RHO
            prepare(radius, ov)
            for i in range(mu.shape[0]):
                out[i, j] = walk(ov, base[j], mu[i, j], radius, step, n_steps, runs)
        return out

    rng = np.random.default_rng(5)
    seen = []
    for _ in range(60):
        n_o, n_b = int(rng.integers(1, 12)), 300
        radius = float(rng.uniform(0.05, 0.6))
        step_deg = float(rng.choice([0.5, 2.0, 5.0, 12.5, 45.0, 90.0]))
        n_steps = int(np.floor(float(rng.uniform(0, 180)) / step_deg + 1e-9))
        base = rng.uniform(-np.pi, np.pi, n_b)
        spread = float(rng.choice([0.3, 1.0, np.pi]))  # opponents round the path
        beta = np.where(rng.random((n_o, n_b)) < 0.8,
                        base + np.pi + rng.uniform(-spread, spread, (n_o, n_b)),
                        rng.uniform(-np.pi, np.pi, (n_o, n_b)))
        rho = radius * (1.0 + rng.uniform(1e-9, 8.0, (n_o, n_b)))
        qx, qy = rho * np.cos(beta), rho * np.sin(beta)  # opponent relative to p
        beta = libm.arctan2(qy, qx)  # as _avoid_obstacles
        mu = rng.uniform(0.2, 4.0, (n_mu, n_b))
        mu[2] = mu[0]  # a length searched again after another
        mu[3] = rng.choice([0.3, 6.0, 9.0], n_b)  # 6 and 9: beyond every tangent here
        step = np.radians(step_deg)
        got = offsets(base, qx, qy, rho, mu, radius, float(step), n_steps)
        for i in range(n_mu):
            want = _first_free_offset(base, _block_cosines(rho, mu[i], radius), beta, step,
                                      n_steps)
            np.testing.assert_array_equal(got[i], want)
            seen.append(want)
    k = np.concatenate(seen)
    # + and − detours, near and far (several runs walked past), and none.
    assert min(np.sum(k == 0), np.sum(k == 1), np.sum(k == -1), np.sum(k > 3),
               np.sum(k < -3)) > 100


def test_numba_uses_no_svml() -> None:
    # With Intel SVML, the loops LLVM vectorises (atan2 over the opponents) would call
    # SVML's functions, not libm's, and the kernel would no longer match numpy bit for bit.
    assert not numba.config.USING_SVML
