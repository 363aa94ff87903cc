"""``gss calibrate --plot``: the reliability diagram of p_own and p_opp.

One panel an event (own team next, opponents next): the mean forecast of each bin
against the observed frequency, with the match-bootstrap band; the diagonal is a
perfectly calibrated forecast, the dashed line the training base rate. Below each,
how many decisions fall in each bin. matplotlib is imported inside the function
(Agg backend).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

__all__ = ["plot_reliability"]


def plot_reliability(report: dict[str, Any], path: str | Path) -> Path:
    """Draw the reliability diagram of a :func:`~.calibration.calibrate` report."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    blocks = (("p_own: own team scores next", report), ("p_opp: opponents score next",
                                                         report["opp"]))
    fig, axes = plt.subplots(2, 2, figsize=(10, 6.4), sharex=True,
                             gridspec_kw={"height_ratios": [3, 1]})
    for col, (title, b) in enumerate(blocks):
        ax, hx = axes[0, col], axes[1, col]
        bins = [x for x in b["bins"] if x["n"]]
        mp = [x["mean_p"] for x in bins]
        fr = [x["freq"] for x in bins]
        lo = [x["band"][0] if x["band"][0] is not None else x["freq"] for x in bins]
        hi = [x["band"][1] if x["band"][1] is not None else x["freq"] for x in bins]
        ax.plot([0, 1], [0, 1], color="0.6", lw=1, ls=":", label="perfect calibration")
        ax.axhline(b["base_rate_train"], color="#7f8c8d", lw=1, ls="--",
                   label=f"climatology {b['base_rate_train']:.3f}")
        ax.fill_between(mp, lo, hi, color="#e67e22", alpha=0.25, label="95% match bootstrap")
        ax.plot(mp, fr, "o-", color="#c0392b", label="GSS term (paper's constants)")
        ax.set_xlim(0, 1)
        ax.set_ylim(0, 1)
        ax.set_ylabel(f"observed frequency (H = {report.get('horizon_s', 30):g} s)")
        ax.set_title(f"{title}\nBrier {b['brier']:.4f} (climatology "
                     f"{b['brier_climatology']:.4f}, baseline {b['brier_baseline']:.4f})",
                     fontsize=10)
        ax.legend(loc="upper left", fontsize=8)
        centres = [(x["lo"] + x["hi"]) / 2 for x in b["bins"]]
        hx.bar(centres, [x["n"] for x in b["bins"]], width=0.09, color="#7a9cc6")
        hx.set_yscale("symlog")
        hx.set_xlabel("forecast probability")
        hx.set_ylabel("decisions")
    fig.suptitle(f"Reliability on {report['matches']['test']} held-out matches "
                 f"({report['n']} decisions)")
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
