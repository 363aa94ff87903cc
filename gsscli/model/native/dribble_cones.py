"""The obstacle search of eq. 20's kick choice: the cones of blocked axes and the offset walk.

Helpers of :mod:`gsscli.model.native.dribble_kernel` (its own module to keep each file
short): for one objective point, the cone of kick-axis directions each opponent
blocks, the runs of blocked offsets (axis = straight axis + kδ) and the walk to the
first free offset, + before − on a tie. Bit for bit the numpy code's
``_block_cosines`` and ``_first_free_offset`` (tests/model/dribble_reference.py).
"""

from __future__ import annotations

import math

import numba
import numpy as np

from gsscli.model.native.scalar import _max, _min, _wrap

__all__ = ["_block_cosine", "_centre", "_cone", "_cone_cosine", "_div", "_first_free_offset",
           "_prepare_cones", "_runs", "_walk"]

PI = math.pi
TWO_PI = 2.0 * math.pi  # geometry.TWO_PI
INV_TWO_PI = 1.0 / TWO_PI  # the factor of geometry.wrap_into
DEG2RAD = math.pi / 180.0  # np.radians(x) computes x * (π / 180)
INF = math.inf
NAN = math.nan

# Layout of the ``consts`` argument of :func:`kick_choice`.
V_DRIBBLE, OMEGA, BLOCK_RADIUS, AVOID_STEP_DEG, AVOID_MAX_DEG = range(5)
N_CONSTS = 5
NOT_SEARCHED = -(2**62)  # no offset found yet (offsets are within ±n_steps)
# Rows of the per-kick values of the current point: t_d, Δθ, the axis, cos and sin of it.
T, ROT, AXIS, COS, SIN = range(5)
# Rows of the per-opponent values of the current point: the opponent relative to p_m and
# its distance ρ (:func:`_opponents`), its cone's centre and the parts 1/ρ, ρ² − R²,
# √(ρ² − R²)⁺ of its cosine (:func:`_prepare_cones`), and the min(μ, √(ρ² − R²)⁺) its
# run was last computed for (:func:`_runs`); and of the runs: lo, hi.
QX, QY, RHO, CENTRE, INV, RR, TANGENT, RUN_MP = range(8)
N_OV = 8
LO, HI = range(2)



@numba.njit(cache=False)
def _div(a: float, b: float) -> float:
    """Return a / b with numpy's IEEE result for b = 0 (±inf, or NaN for 0/0), never raising."""
    if b != 0.0:
        return a / b
    if a != a or a == 0.0:
        return NAN
    return INF if (a > 0.0) == (math.copysign(1.0, b) > 0.0) else -INF




@numba.njit(cache=False)
def _cone(rho: float, radius: float) -> tuple[float, float, float]:
    """Return the parts of :func:`_block_cosine` free of the kick: 1/ρ, ρ² − R², √(ρ² − R²)⁺."""
    inv = _div(1.0, rho)
    rr = rho * rho - radius * radius
    return inv, rr, math.sqrt(_max(rr, 0.0))


@numba.njit(cache=False)
def _cone_cosine(inv: float, rr: float, tangent: float, rho: float, mu: float,
                 radius: float) -> float:
    """Return :func:`_block_cosine` from the parts :func:`_cone` computed."""
    mp = _min(mu, tangent)
    c = _div(0.5 * rr * inv, mp) + mp * (0.5 * inv)
    c = _min(c, 2.0)
    if rho <= radius:
        c = -2.0
    return c


@numba.njit(cache=False)
def _block_cosine(rho: float, mu: float, radius: float) -> float:
    """Cosine of the half-width w of the cone of axis directions one opponent blocks.

    A kick path is the segment of length μ from p back to the kick spot. An opponent at
    distance ρ from p lies within R of it iff the axis is within w of the opponent's
    direction (seen from the spot's side), with cos w = c_end(min(μ, √(ρ² − R²))),
    c_end(μ) = (ρ² − R² + μ²) / (2ρμ); no direction at all when it is ≥ 1 (capped at 2);
    every direction (−2) when ρ ≤ R. As dribble._block_cosines (whose
    (0.5·(ρ² − R²)·(1/ρ)) / μ' + μ'·(0.5·(1/ρ)) it computes, in that order).

    Parameters
    ----------
    rho : distance from the opponent to p; mu : the kick's μ_r,l; radius : R.
    """
    inv, rr, tangent = _cone(rho, radius)
    return _cone_cosine(inv, rr, tangent, rho, mu, radius)


@numba.njit(cache=False, inline="always")
def _prepare_cones(radius: float, ov: np.ndarray) -> None:
    """Write, per opponent, what the obstacle search at p_m needs for every kick.

    Rows of ``ov`` (:data:`N_OV`, O) read: RHO (:func:`_opponents`); written: INV, RR,
    TANGENT, the parts 1/ρ, ρ² − R², √(ρ² − R²)⁺ of its cosine (:func:`_cone`), and
    CENTRE and RUN_MP NaN: not computed yet (:func:`_runs` computes them when needed).
    """
    for o in range(ov.shape[1]):
        ov[INV, o], ov[RR, o], ov[TANGENT, o] = _cone(ov[RHO, o], radius)
        ov[CENTRE, o] = NAN
        ov[RUN_MP, o] = NAN


@numba.njit(cache=False, inline="always")
def _centre(ov: np.ndarray, o: int, base: float) -> float:
    """Return the centre c = wrap(β + π − α₀) of opponent o's cone relative to the axis α₀.

    β = atan2(qy, qx) is the direction from p_m to the opponent (rows QX, QY of ``ov``);
    the cone's axis is the α with α + π pointing at it. Computed the first time a kick's
    run needs it, then kept in row CENTRE (never NaN once computed: β and α₀ are finite).
    """
    c = ov[CENTRE, o]
    if c != c:
        c = _wrap(math.atan2(ov[QY, o], ov[QX, o]) + PI - base)
        ov[CENTRE, o] = c
    return c


@numba.njit(cache=False, inline="always")
def _runs(ov: np.ndarray, base: float, mu: float, radius: float, step: float,
          runs: np.ndarray) -> None:
    """Write the run of axis offsets [lo, hi] (axis = α₀ + kδ) each opponent blocks.

    An opponent blocks the open interval of offsets ((c − w)/δ, (c + w)/δ), with c the
    centre of its cone relative to the straight axis α₀ (:func:`_centre`) and w its
    half-width (:func:`_block_cosine`); an empty run (lo = 1, hi = 0) if it blocks no axis.

    The run depends on the kick only through μ' = min(μ, √(ρ² − R²)⁺) (what
    :func:`_cone_cosine` takes of μ): an opponent whose μ' is the last searched kick's
    at this point (row RUN_MP, bit for bit) keeps the run written then — kicks longer
    than the opponent's tangent share it. So the same runs, with fewer arc cosines.

    Parameters
    ----------
    ov : (:data:`N_OV`, O) the opponents' values (:func:`_prepare_cones`); updated.
    base : α₀; mu : the kick's μ_r,l; radius : R; step : δ (rad).
    runs : (2, O) rows LO, HI: written (kept where μ' is the last kick's).
    """
    for o in range(ov.shape[1]):
        mp = _min(mu, ov[TANGENT, o])
        if mp == ov[RUN_MP, o]:  # this opponent's run of the last kick searched here
            continue
        ov[RUN_MP, o] = mp
        # _cone_cosine takes min(mp, tangent) = mp again: the same bits as with μ
        cos_hw = _cone_cosine(ov[INV, o], ov[RR, o], ov[TANGENT, o], ov[RHO, o], mp, radius)
        if cos_hw >= 1.0:  # this opponent blocks no axis of this kick
            runs[LO, o] = 1
            runs[HI, o] = 0
        else:
            w = math.acos(_min(_max(cos_hw, -1.0), 1.0))
            centre = _centre(ov, o, base)
            runs[LO, o] = int(np.floor((centre - w) / step)) + 1
            runs[HI, o] = int(np.ceil((centre + w) / step)) - 1


@numba.njit(cache=False, inline="always")
def _walk(runs: np.ndarray, sign: int) -> int:
    """Return the first offset ≥ 1 past every run; ``sign`` −1 walks the mirrored runs [−hi, −lo].

    Walking up from +1, every run that contains the current offset moves it just past
    the run's end; one pass over the runs at a time, until a pass moves nothing (each run
    is passed at most once, so as many passes as runs suffice). Walking down from −1 is
    walking up past the mirrored runs. ``runs``: (2, O), rows LO, HI.
    """
    at = 1
    n = runs.shape[1]
    for _ in range(n):
        moved = False
        for o in range(n):
            a = runs[LO, o] if sign > 0 else -runs[HI, o]
            b = runs[HI, o] if sign > 0 else -runs[LO, o]
            if a <= at and at <= b:
                at = b + 1
                moved = True
        if not moved:
            break
    return at


@numba.njit(cache=False, inline="always")
def _first_free_offset(ov: np.ndarray, base: float, mu: float, radius: float, step: float,
                       n_steps: int, runs: np.ndarray) -> int:
    """First free axis offset k (axis = α₀ + kδ, α₀ = ``base``) in the order +1, −1, +2, −2, …, ±n.

    The nearer free side wins, + on a tie; 0 when no offset within ±``n_steps`` is free.
    ``ov``: (:data:`N_OV`, O) from :func:`_prepare_cones`; ``runs``: (2, O) integer
    scratch, kept between the kicks of one point (:func:`_runs`).
    """
    _runs(ov, base, mu, radius, step, runs)
    up = _walk(runs, 1)
    down = _walk(runs, -1)  # |offset| of the first free axis on the − side
    up_ok = up <= n_steps
    down_ok = down <= n_steps
    if up_ok and (not down_ok or up <= down):
        return up
    return -down if down_ok else 0
