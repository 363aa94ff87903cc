"""``gss report --plot``: the distribution of goal differences per pairing.

One panel a pairing: a bar per goal difference (first team's goals minus the
second's) counting the matches that ended so, the mean as a line and its 95%
intervals (t and bootstrap) as bands. matplotlib is imported inside the function,
with the Agg backend, so importing this module costs nothing and needs no display.
"""

from __future__ import annotations

from collections import Counter
from pathlib import Path
from typing import Any

__all__ = ["plot_goal_differences"]


def plot_goal_differences(summary: dict[str, Any], path: str | Path) -> Path:
    """Draw the goal-difference distributions of ``summary``'s pairings to ``path``.

    Parameters
    ----------
    summary
        A tournament summary (``summary.json``, :func:`gsscli.tournament.summary.summarize`).
    path
        The image file; its suffix picks the format (``.png``, ``.svg``, ``.pdf``).

    Returns
    -------
    Path
        ``path``.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    pairings = [p for p in summary["pairings"] if p["matches"]]
    if not pairings:
        raise ValueError("no match has been played yet: nothing to plot")
    diffs = [[m["score"][0] - m["score"][1] for m in p["matches"]] for p in pairings]
    everything = [0, *(x for d in diffs for x in d)]
    lo, hi = min(everything) - 1, max(everything) + 1
    fig, axes = plt.subplots(len(pairings), 1, figsize=(10, 1.6 + 2.6 * len(pairings)),
                             sharex=True, squeeze=False)
    for ax, p, d in zip(axes[:, 0], pairings, diffs, strict=True):
        s = p["summary"]
        counts = Counter(d)
        xs = sorted(counts)
        top = max(counts.values())
        ax.bar(xs, [counts[x] for x in xs], width=0.8, color="#7a9cc6", edgecolor="#34506e",
               label="matches")
        ax.axvline(0, color="0.4", lw=0.8, ls=":")
        ax.axvline(s["mean_diff"], color="#c0392b", lw=1.5, label=f"mean {s['mean_diff']:+.2f}")
        # The intervals as bars above the histogram, the mean marked on each.
        for k, (key, colour, name) in enumerate((("ci_t", "#c0392b", "t"),
                                                  ("ci_bootstrap", "#e67e22", "bootstrap"))):
            lo_ci, hi_ci = s[key]
            if lo_ci is None or hi_ci is None:
                continue
            m = s["mean_diff"]
            ax.errorbar([m], [top + 1.0 + 0.7 * k], xerr=[[m - lo_ci], [hi_ci - m]],
                        fmt="o", color=colour, capsize=5, lw=2,
                        label=f"95% interval ({name}) [{lo_ci:+.2f}, {hi_ci:+.2f}]")
        ax.set_ylim(0, top + 2.2)
        a, b = p["teams"]
        ax.set_title(f"{a} vs {b}: {s['wins']}-{s['draws']}-{s['losses']} in {s['n']} "
                     f"matches, p = {s['p_value']:.3g} ({s['test_name']})", fontsize=10,
                     parse_math=False)  # team names are literal text, never mathtext
        ax.set_ylabel("matches")
        ax.yaxis.get_major_locator().set_params(integer=True)
        ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
        ax.set_xlim(lo - 0.5, hi + 0.5)
    axes[-1, 0].set_xlabel("goal difference per match (first team's goals − second team's)")
    fig.suptitle(f"{summary.get('name') or 'Tournament'}: goal differences", fontweight="bold",
                 parse_math=False)
    fig.tight_layout()
    out = Path(path)
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
