"""Matplotlib figures: the field, robots, decision maps (paper Fig. 2).

Only this module imports matplotlib, and only when a picture is asked for.
Every figure has a title, axes in metres and a colour bar that says what it shows.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

from gsscli.configs.models import FieldConfig, KickTable
from gsscli.model.geometry import FloatArray

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from gsscli.model.decision import DecisionMap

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
    """Draw the ball at ``xy`` (2,), radius in m (at least 0.04 m, so it shows)."""
    from matplotlib.patches import Circle

    ax.add_patch(Circle((float(xy[0]), float(xy[1])), max(radius, 0.04), fc="#ff8c00",
                        ec="black", lw=0.8, zorder=8, label="ball"))


def decision_figure(
    dm: DecisionMap, fld: FieldConfig, own: FloatArray, opp: FloatArray, robot_radius: float,
    title: str, top: int = 0,
) -> Figure:
    """Draw the field with the polar decision map coloured by final score π̂ (Fig. 2)."""
    plt = _plt()
    fig, ax = plt.subplots(figsize=(10, 7), dpi=120)
    draw_field(ax, fld)
    pts = dm.points.reshape(-1, 2)
    score = dm.score.ravel()
    feas = dm.feasible.ravel()
    sc = ax.scatter(pts[feas, 0], pts[feas, 1], c=score[feas], cmap="viridis", s=18, linewidths=0.2,
                    # The colour range is the map's own, so that its shape shows even
                    # when every score is far from 1.
                    vmin=float(np.min(score[feas])) if feas.any() else -1.0,
                    vmax=float(np.max(score[feas])) if feas.any() else 1.0,
                    zorder=3, edgecolors="black")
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
    from gsscli.model.scoring import gss_values

    plt = _plt()
    fld = sit.team.field
    hl = fld.half_length + fld.border_end_m
    hw = fld.half_width + fld.border_side_m
    xs = np.arange(-hl, hl + 1e-9, resolution_m)
    ys = np.arange(-hw, hw + 1e-9, resolution_m)
    gx, gy = np.meshgrid(xs, ys)
    vals = gss_values(sit.team.model, np.stack([gx.ravel(), gy.ravel()], axis=1), sit.own,
                      sit.opponents).reshape(gx.shape)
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


_SQRT_2PI = math.sqrt(2 * math.pi)


#: Trials to overlay on :func:`kicks_figure`: kick name → (x, y, outlier) arrays of
#: shape (n,), the stop points in the kicker's frame (m; +x its heading).
KickTrials = Mapping[str, tuple[FloatArray, FloatArray, "npt.NDArray[np.bool_]"]]


def _draw_trials(ax: Axes, table: KickTable, trials: KickTrials, colours: Any) -> None:
    """Each trial's stop point, coloured as its kick's region; outliers as crosses."""
    names = table.names()
    for name, (x, y, out) in trials.items():
        c = colours(names.index(name) % 10) if name in names else "#777777"
        ax.scatter(x[~out], y[~out], s=14, color=c, edgecolors="black", linewidths=0.4,
                   zorder=4.5)
        if out.any():
            ax.scatter(x[out], y[out], s=40, marker="x", color=c, linewidths=1.8, zorder=4.6)
    n = sum(len(x) for x, _, _ in trials.values())
    k = sum(int(o.sum()) for _, _, o in trials.values())
    ax.scatter([], [], s=14, color="white", edgecolors="black", linewidths=0.4,
               label=f"{n} trials (where the ball stopped)")
    if k:
        ax.scatter([], [], s=40, marker="x", color="black",
                   label=f"{k} flagged outlier(s): |modified z| > 3.5")


def kicks_figure(table: KickTable, robot_radius: float = 0.12,
                 resolution_m: float = 0.02, trials: KickTrials | None = None) -> Figure:
    r"""Draw a kick table around a robot (paper Fig. 1a).

    Each kick's polar rectangle μ ± σ, its mean stop point, over the density of where
    the ball stops.

    The robot sits at the origin facing +x; a kick stops the ball at polar
    coordinates (r, θ) from the ball, r ~ N(μ_r, σ_r²), θ ~ N(μ_θ, σ_θ²)
    independent (paper sec. 3.2). The background is, at each point, the largest
    stopping-point density over the kicks,

    .. math:: p_l(x, y) = \frac{1}{r}\, \mathcal N(r; \mu_{r,l}, \sigma_{r,l}^2)\,
              \mathcal N(\theta; \mu_{\theta,l}, \sigma_{\theta,l}^2)

    (1/m²; the 1/r is the polar area element), so the picture shows how far each
    kick's outcome spreads as well as where it aims. ``trials`` (:data:`KickTrials`)
    overlays measured stop points, e.g. those a table was fitted from.
    """
    from matplotlib.colors import LogNorm
    from matplotlib.patches import Circle, Wedge

    plt = _plt()
    fig, ax = plt.subplots(figsize=(9, 7.5), dpi=120)
    # Frame the 2σ regions (and the robot), not a whole circle around it.
    edge = np.array([((k.mu_r + s_r * 2 * k.sigma_r) * math.cos(k.mu_theta + s_t * k.sigma_theta),
                      (k.mu_r + s_r * 2 * k.sigma_r) * math.sin(k.mu_theta + s_t * k.sigma_theta))
                     for k in table.kicks for s_r in (-1, 0, 1) for s_t in (-2, -1, 0, 1, 2)]
                    + [(-0.5, -0.5), (0.5, 0.5)]
                    + [(float(x), float(y)) for xs_, ys_, _ in (trials or {}).values()
                       for x, y in zip(xs_, ys_, strict=True)])
    (x0, y0), (x1, y1) = edge.min(axis=0) - 0.35, edge.max(axis=0) + 0.35
    xs = np.arange(x0, x1 + 1e-9, resolution_m)
    ys = np.arange(y0, y1 + 1e-9, resolution_m)
    gx, gy = np.meshgrid(xs, ys)
    r = np.hypot(gx, gy)
    th = np.arctan2(gy, gx)
    dens = np.zeros_like(r)
    with np.errstate(divide="ignore", invalid="ignore"):
        for k in table.kicks:
            dth = np.angle(np.exp(1j * (th - k.mu_theta)))  # wrapped to (−π, π]
            p_r = np.exp(-0.5 * ((r - k.mu_r) / k.sigma_r) ** 2) / (k.sigma_r * _SQRT_2PI)
            p_th = np.exp(-0.5 * (dth / k.sigma_theta) ** 2) / (k.sigma_theta * _SQRT_2PI)
            dens = np.maximum(dens, p_r * p_th / np.maximum(r, 1e-3))
    top = float(dens.max())
    im = ax.imshow(np.clip(dens, top * 1e-3, None), origin="lower",
                   extent=(xs[0], xs[-1], ys[0], ys[-1]), cmap="Greys",
                   norm=LogNorm(vmin=top * 1e-3, vmax=top), zorder=0, alpha=0.85)
    colours = plt.get_cmap("tab10")
    for n, k in enumerate(table.kicks):
        c = colours(n % 10)
        lo, hi = max(k.mu_r - k.sigma_r, 0.0), k.mu_r + k.sigma_r
        a0 = math.degrees(k.mu_theta - k.sigma_theta)
        a1 = math.degrees(k.mu_theta + k.sigma_theta)
        ax.add_patch(Wedge((0, 0), hi, a0, a1, width=hi - lo, fc=(*c[:3], 0.25), ec=c, lw=2,
                           zorder=3,
                           label=f"{k.name}: μ_r {k.mu_r:.2f} ± {k.sigma_r:.2f} m, "
                                 f"μ_θ {k.mu_theta_deg:+.0f} ± {k.sigma_theta_deg:.1f}°"
                                 + (" (measured)" if k.status == "measured" else "")))
        mx, my = k.mu_r * math.cos(k.mu_theta), k.mu_r * math.sin(k.mu_theta)
        ax.plot(mx, my, marker="o", ms=5, color=c, mec="black", zorder=4)
        cos, sin = math.cos(k.mu_theta), math.sin(k.mu_theta)
        ha = "left" if cos > 0.3 else "right" if cos < -0.3 else "center"
        va = "bottom" if sin > 0.3 else "top" if sin < -0.3 else "center"
        ax.text((hi + 0.08) * cos, (hi + 0.08) * sin, k.name, ha=ha, va=va, fontsize=9, zorder=5,
                fontweight="bold", color="black",
                bbox={"boxstyle": "round,pad=0.2", "fc": "white", "ec": c, "alpha": 0.9})
    if trials:
        _draw_trials(ax, table, trials, colours)
    ax.add_patch(Circle((0, 0), robot_radius, fc=OWN_COLOUR, ec="black", lw=0.8, zorder=6))
    ax.plot([0, 1.6 * robot_radius], [0, 0], color="black", lw=2, zorder=7)
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal")
    ax.grid(True, color="#999999", lw=0.4, alpha=0.5)
    ax.set_xlabel("x (m) — the robot's heading →")
    ax.set_ylabel("y (m) — left of the robot")
    title = f"Kick table {table.name}: where the ball stops, μ ± σ of each kick"
    ax.set_title(title)
    cb = fig.colorbar(im, ax=ax, shrink=0.7, pad=0.02)
    cb.set_label("stopping-point density of the likeliest kick there (1/m², log scale)")
    # Plain tick labels: the default ones are mathtext, drawn raw when math is off.
    from matplotlib.ticker import FuncFormatter, NullFormatter

    cb.ax.yaxis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    cb.ax.yaxis.set_minor_formatter(NullFormatter())
    leg = ax.legend(loc="upper left", fontsize=8, framealpha=0.9, bbox_to_anchor=(0.0, -0.1),
                    ncol=2, title=f"source: {table.source}" if table.source else None,
                    title_fontsize=8)
    leg.get_title().set_color("#555555")
    fig.tight_layout()
    return fig
