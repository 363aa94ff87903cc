"""Matplotlib figures: the field, robots, decision maps (paper Fig. 2).

Only this module imports matplotlib, and only when a picture is asked for.
Every figure has a title, axes in metres and a colour bar that says what it shows.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from gsscli.config import FieldConfig
from gsscli.geometry import FloatArray

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from gsscli.decision import DecisionMap

OWN_COLOUR = "#d62728"  # the paper draws the deciding team red
OPP_COLOUR = "#1f5fbf"  # and the opponents blue
CARPET = "#6b8f6b"
LINE = "white"


def _plt() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def draw_field(ax: Axes, fld: FieldConfig) -> None:
    """Carpet, lines, centre circle, penalty areas and goals, to scale (m)."""
    from matplotlib.patches import Circle, Rectangle

    hl, hw = fld.half_length, fld.half_width
    ax.add_patch(Rectangle((-hl - fld.border_end_m, -hw - fld.border_side_m),
                           fld.length_m + 2 * fld.border_end_m,
                           fld.width_m + 2 * fld.border_side_m, color=CARPET, zorder=0))
    ax.add_patch(Rectangle((-hl, -hw), fld.length_m, fld.width_m, fill=False, ec=LINE, lw=1.5,
                           zorder=1))
    ax.plot([0, 0], [-hw, hw], color=LINE, lw=1.2, zorder=1)
    ax.add_patch(Circle((0, 0), fld.centre_circle_diameter_m / 2, fill=False, ec=LINE, lw=1.2,
                        zorder=1))
    pa_w, pa_d = fld.penalty_area_width_m, fld.penalty_area_depth_m
    for sx in (-1, 1):
        x0 = hl - pa_d if sx > 0 else -hl
        ax.add_patch(Rectangle((x0, -pa_w / 2), pa_d, pa_w, fill=False, ec=LINE, lw=1.2,
                               zorder=1))
        gx = hl if sx > 0 else -hl - fld.goal_depth_m
        colour = "#ffd54f" if sx > 0 else "#90caf9"  # attacked goal yellow, own goal light blue
        ax.add_patch(Rectangle((gx, -fld.half_goal), fld.goal_depth_m, fld.goal_width_m,
                               color=colour, alpha=0.9, zorder=1))
    yt = hw - fld.throw_in_inset_m
    xt = hl - fld.throw_in_end_margin_m
    for sy in (-1, 1):
        ax.plot([-xt, xt], [sy * yt, sy * yt], color=LINE, lw=0.6, ls=(0, (4, 4)), alpha=0.6,
                zorder=1)
    ax.set_xlim(-hl - fld.border_end_m - 0.05, hl + fld.border_end_m + 0.05)
    ax.set_ylim(-hw - fld.border_side_m - 0.05, hw + fld.border_side_m + 0.05)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m) — attacking →")
    ax.set_ylabel("y (m)")


def draw_robots(ax: Axes, poses: FloatArray, colour: str, radius: float, label: str,
                numbers: bool = True) -> None:
    """Robots as discs with a heading tick, numbered from 0 (0 = goalkeeper)."""
    from matplotlib.patches import Circle

    for i, (x, y, th) in enumerate(poses):
        ax.add_patch(Circle((x, y), radius, fc=colour, ec="black", lw=0.8, zorder=5,
                            label=label if i == 0 else None))
        ax.plot([x, x + 1.6 * radius * math.cos(th)], [y, y + 1.6 * radius * math.sin(th)],
                color="black", lw=1.6, zorder=6)
        if numbers:
            ax.text(x, y, str(i), ha="center", va="center", fontsize=7, color="white",
                    zorder=7, fontweight="bold")


def draw_ball(ax: Axes, xy: FloatArray, radius: float = 0.042) -> None:
    from matplotlib.patches import Circle

    ax.add_patch(Circle((float(xy[0]), float(xy[1])), max(radius, 0.04), fc="#ff8c00",
                        ec="black", lw=0.8, zorder=8, label="ball"))


def decision_figure(
    dm: DecisionMap, fld: FieldConfig, own: FloatArray, opp: FloatArray, robot_radius: float,
    title: str, top: int = 0,
) -> Figure:
    """The field with the polar decision map coloured by final score π̂ (Fig. 2)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(10, 7), dpi=120)
    draw_field(ax, fld)
    pts = dm.points.reshape(-1, 2)
    score = dm.score.ravel()
    feas = dm.feasible.ravel()
    sc = ax.scatter(pts[feas, 0], pts[feas, 1], c=score[feas], cmap="viridis", s=18, linewidths=0.2,
                    vmin=max(-1.0, float(np.min(score[feas])) if feas.any() else -1.0),
                    vmax=1.0, zorder=3, edgecolors="black")
    if (~feas).any():
        ax.scatter(pts[~feas, 0], pts[~feas, 1], c="#555555", s=4, zorder=2, alpha=0.5,
                   label="infeasible (π̂ = −1)")
    draw_robots(ax, own, OWN_COLOUR, robot_radius, "own team (attacks +x)")
    draw_robots(ax, opp, OPP_COLOUR, robot_radius, "opponents")
    draw_ball(ax, dm.ball, fld.ball_radius_m)
    a = dm.action()
    ax.plot(*a.target, marker="o", ms=13, mfc="none", mec="red", mew=2.5, zorder=9, ls="none",
            label=f"chosen: {a.kick}, π̂ = {a.score:.3f}")
    ax.annotate("", xy=a.target, xytext=(float(dm.ball[0]), float(dm.ball[1])),
                arrowprops={"arrowstyle": "->", "color": "red", "lw": 1.5}, zorder=9)
    if a.out_of_field:
        ax.plot(*a.replaced, marker="X", ms=11, color="red", mec="black", zorder=9,
                label="where the referee replaces it")
    for alt in dm.alternatives(top) if top else []:
        ax.plot(*alt.target, marker="o", ms=8, mfc="none", mec="orange", mew=1.5, zorder=9,
                ls="none")
    # Show the chosen point and alternatives even when they lie beyond the carpet.
    shown = np.array([a.target, *[alt.target for alt in dm.alternatives(top)]] if top
                     else [a.target])
    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    ax.set_xlim(min(x0, shown[:, 0].min() - 0.15), max(x1, shown[:, 0].max() + 0.15))
    ax.set_ylim(min(y0, shown[:, 1].min() - 0.15), max(y1, shown[:, 1].max() + 0.15))
    cb = fig.colorbar(sc, ax=ax, shrink=0.8)
    cb.set_label("final score π̂ = π̃ − ν₂·t_d (eq. 21)")
    ax.set_title(title)
    ax.legend(loc="upper left", fontsize=7, framealpha=0.85, bbox_to_anchor=(0.0, -0.08),
              ncol=3)
    fig.tight_layout()
    return fig


def save(fig: Figure, path: str | Path) -> Path:
    """Write a figure (format from the suffix) and close it."""
    plt = _plt()
    p = Path(path)
    fig.savefig(p, bbox_inches="tight")
    plt.close(fig)
    return p


def heatmap_figure(sit: Any, resolution_m: float = 0.04) -> Figure:
    """GSS over the whole field for the ball at every point, robots fixed.

    A value surface like the expected-threat maps of soccer analytics: where would
    we like the ball to be, given where everybody stands?
    """
    from gsscli.scoring import gss

    plt = _plt()
    fld = sit.team.field
    hl = fld.half_length + fld.border_end_m
    hw = fld.half_width + fld.border_side_m
    xs = np.arange(-hl, hl + 1e-9, resolution_m)
    ys = np.arange(-hw, hw + 1e-9, resolution_m)
    gx, gy = np.meshgrid(xs, ys)
    vals = gss(sit.team.model, np.stack([gx.ravel(), gy.ravel()], axis=1), sit.own,
               sit.opponents).gss.reshape(gx.shape)
    fig, ax = plt.subplots(figsize=(10, 7), dpi=120)
    draw_field(ax, fld)
    im = ax.imshow(vals, origin="lower", extent=(xs[0], xs[-1], ys[0], ys[-1]), cmap="RdBu_r",
                   vmin=-1, vmax=1, alpha=0.9, zorder=0.5, interpolation="bilinear")
    radius = sit.team.robot.radius_m
    draw_robots(ax, sit.own, OWN_COLOUR, radius, "own team (attacks +x)")
    draw_robots(ax, sit.opponents, OPP_COLOUR, radius, "opponents")
    draw_ball(ax, sit.ball, fld.ball_radius_m)
    cb = fig.colorbar(im, ax=ax, shrink=0.8)
    cb.set_label("GSS if the ball were here = P(we score next) − P(they score next)")
    ax.set_title(f"{sit.name}: Game Situation Score over the field (robots fixed)")
    ax.legend(loc="upper left", fontsize=7, framealpha=0.85, bbox_to_anchor=(0.0, -0.08),
              ncol=3)
    fig.tight_layout()
    return fig
