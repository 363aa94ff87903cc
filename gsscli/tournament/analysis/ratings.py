"""Ratings from many teams' results: round-robin cross tables and Bradley–Terry strengths.

Split from :mod:`.stats` (which holds the per-pairing summaries, intervals and
tests); pure functions over match scores, no I/O.

References
----------
.. [4] D. R. Hunter, "MM algorithms for generalized Bradley–Terry models",
   Annals of Statistics 32 (2004) 384–406.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from gsscli.tournament.analysis.common import ELO_PER_NAT, FloatArray, _ToDict, _z

__all__ = ["BTResult", "CrossTable", "bradley_terry", "cross_table"]


@dataclass(frozen=True)
class BTResult(_ToDict):
    r"""Bradley–Terry fit; per-team tuples are in the order of ``teams``.

    ``rating`` and its interval ``(rating_lo, rating_hi)`` are on the Elo scale and sum
    to zero; ``se`` is the standard error of ``rating``; ``log_strength`` is in nats.
    ``covariance`` is the ``(k, k)`` covariance of ``rating`` (Elo²). ``differences``
    holds, for every ``i < j``, the difference ``rating[i] - rating[j]`` with its
    standard error :math:`\sqrt{C_{ii} + C_{jj} - 2C_{ij}}` and Wald interval, as
    ``{"a", "b", "diff", "se", "lo", "hi"}`` (``a``, ``b`` team names) — a
    difference's interval is not the two ratings' intervals combined, since the
    ratings are correlated.
    """

    teams: tuple[str, ...]
    log_strength: tuple[float, ...]
    rating: tuple[float, ...]
    se: tuple[float, ...]
    rating_lo: tuple[float, ...]
    rating_hi: tuple[float, ...]
    covariance: tuple[tuple[float, ...], ...]
    differences: tuple[dict[str, Any], ...]
    regularized: bool
    converged: bool
    n_iter: int
    confidence: float


def _strongly_connected(w: FloatArray) -> bool:
    """Whether every team reaches every other along "has won against" edges (``w > 0``).

    So it is iff every team is reached from team 0 both along the edges and against
    them (a handful of teams: a breadth-first search each way).
    """
    edges = np.asarray(w) > 0
    for graph in (edges, edges.T):
        seen = np.zeros(edges.shape[0], dtype=bool)
        seen[0] = True
        frontier = seen.copy()
        while frontier.any():
            frontier = graph[frontier].any(axis=0) & ~seen
            seen |= frontier
        if not seen.all():
            return False
    return True


def bradley_terry(
    teams: Sequence[str],
    wins: ArrayLike,
    *,
    confidence: float = 0.95,
    tol: float = 1e-10,
    max_iter: int = 10_000,
) -> BTResult:
    r"""Fit Bradley–Terry strengths by Hunter's MM algorithm [4]_.

    ``wins`` has shape ``(k, k)``; ``wins[i, j]`` is the number of wins of team ``i``
    over team ``j``, a draw counting half to each (floats allowed). With
    :math:`\pi_i = e^{\theta_i}`, :math:`P(i \succ j) = \pi_i / (\pi_i + \pi_j)`, and the
    MM update, with :math:`W_i = \sum_j w_{ij}` and :math:`n_{ij} = w_{ij} + w_{ji}`, is

    .. math::

        \pi_i \leftarrow W_i \Big/ \sum_{j \ne i} \frac{n_{ij}}{\pi_i + \pi_j}

    followed by centring so that :math:`\sum_i \theta_i = 0`. Ratings are
    :math:`400/\ln 10 \cdot \theta_i`. Intervals are Wald intervals from the observed
    Fisher information, the graph Laplacian with off-diagonal
    :math:`-n_{ij} p_{ij} p_{ji}`; its null space is the constant vector, so under the
    sum-zero constraint the covariance is its Moore–Penrose pseudo-inverse.

    The MLE is finite only if the "beat" graph is strongly connected (Hunter's
    Assumption 1); a team that won, or lost, everything breaks it. Then one virtual
    draw (half a win each way) is added between every two teams, a weak prior that
    pulls ratings toward each other, and ``regularized`` is set.
    """
    w = np.array(wins, dtype=np.float64)
    k = len(teams)
    if w.shape != (k, k) or (w < 0).any():
        raise ValueError(f"wins must be a non-negative ({k}, {k}) matrix, got shape {w.shape}")
    np.fill_diagonal(w, 0.0)
    regularized = k > 1 and not _strongly_connected(w)
    if regularized:
        w = w + 0.5 * (1.0 - np.eye(k))
    n_games = w + w.T
    total_wins = w.sum(axis=1)
    theta = np.zeros(k)
    converged, it = k <= 1, 0
    while not converged and it < max_iter:
        it += 1
        pi = np.exp(theta)
        denom = (n_games / (pi[:, None] + pi[None, :])).sum(axis=1)
        new = np.log(total_wins / denom)
        new -= new.mean()
        converged = bool(np.max(np.abs(new - theta)) < tol)
        theta = new
    p = 1.0 / (1.0 + np.exp(theta[None, :] - theta[:, None]))  # p[i, j] = P(i beats j)
    info = -n_games * p * p.T
    np.fill_diagonal(info, 0.0)
    np.fill_diagonal(info, -info.sum(axis=1))
    cov = ELO_PER_NAT**2 * np.linalg.pinv(info)
    se = np.sqrt(np.clip(np.diag(cov), 0.0, None))
    rating = ELO_PER_NAT * theta
    z = _z(confidence)
    half = z * se
    diffs = []
    for i in range(k):
        for j in range(i + 1, k):
            d = float(rating[i] - rating[j])
            sd = math.sqrt(max(0.0, float(cov[i, i] + cov[j, j] - 2.0 * cov[i, j])))
            diffs.append({"a": teams[i], "b": teams[j], "diff": d, "se": sd,
                          "lo": d - z * sd, "hi": d + z * sd})
    return BTResult(
        teams=tuple(teams),
        log_strength=tuple(theta.tolist()),
        rating=tuple(rating.tolist()),
        se=tuple(se.tolist()),
        rating_lo=tuple((rating - half).tolist()),
        rating_hi=tuple((rating + half).tolist()),
        covariance=tuple(tuple(row) for row in cov.tolist()),
        differences=tuple(diffs),
        regularized=regularized,
        converged=converged,
        n_iter=it,
        confidence=confidence,
    )


@dataclass(frozen=True, eq=False)
class CrossTable(_ToDict):
    """Round-robin cross table; every matrix has shape ``(k, k)``, row vs column.

    ``wins[i, j]``, ``draws[i, j]`` and ``losses[i, j]`` count matches of team ``i``
    against team ``j`` from ``i``'s view (so ``losses == wins.T``, ``draws`` is
    symmetric); ``goals[i, j]`` is the goals ``i`` scored against ``j``.
    """

    teams: tuple[str, ...]
    wins: NDArray[np.int64]
    draws: NDArray[np.int64]
    losses: NDArray[np.int64]
    goals: NDArray[np.int64]

    @property
    def goal_diff(self) -> NDArray[np.int64]:
        """``goal_diff[i, j]``: goals of ``i`` minus goals of ``j`` in their matches."""
        return self.goals - self.goals.T

    @property
    def bt_wins(self) -> FloatArray:
        """Input for :func:`bradley_terry`: ``wins + draws / 2``."""
        return self.wins + 0.5 * self.draws

    def to_dict(self) -> dict[str, Any]:
        """Return the table as plain data, with ``goal_diff``."""
        return {**super().to_dict(), "goal_diff": self.goal_diff.tolist()}


def cross_table(teams: Sequence[str], results: Iterable[tuple[str, str, int, int]]) -> CrossTable:
    """Build a :class:`CrossTable` from ``(team_a, team_b, goals_a, goals_b)`` results.

    An unknown team name raises ``KeyError``; a team playing itself ``ValueError``.
    """
    index = {t: i for i, t in enumerate(teams)}
    rows = [(index[ta], index[tb], int(ga), int(gb)) for ta, tb, ga, gb in results]
    a, b, ga, gb = np.array(rows, dtype=np.int64).reshape(-1, 4).T
    if (a == b).any():
        raise ValueError("a team cannot play itself in a cross table")
    k = len(teams)
    wins, draws, goals = (np.zeros((k, k), dtype=np.int64) for _ in range(3))
    # Every result enters from both sides; add.at accumulates repeated (i, j) pairs.
    for (i, j), g_i, g_j in (((a, b), ga, gb), ((b, a), gb, ga)):
        np.add.at(goals, (i, j), g_i)
        np.add.at(wins, (i, j), g_i > g_j)
        np.add.at(draws, (i, j), g_i == g_j)
    return CrossTable(tuple(teams), wins, draws, wins.T.copy(), goals)
