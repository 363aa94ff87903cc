"""The kernels' constant inputs built once per context: each figure at its layout position.

:attr:`Geometry.kernel_vector` (the rules kernels' ``G_*``), :attr:`ModelContext.kernel_constants`
(the scorer kernel's ``C_*``) and the kick table's :attr:`KickArrays.longest` and
``sigma_keys``; read-only, so that no caller can change what later calls read.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from gsscli.configs.models import FieldConfig, ModelParams, RobotConfig, default_kick_table
from gsscli.model.dribble import KickArrays
from gsscli.model.native import layout as L
from gsscli.model.rules import field_vector
from gsscli.model.scoring import make_context, make_geometry


def test_the_field_vector_holds_each_dimension_at_its_position() -> None:
    geo = dataclasses.replace(make_geometry(FieldConfig()), half_length=3.1, half_width=2.2,
                              half_goal=0.7, throw_in_x=2.1, throw_in_y=1.9, out_shift=0.4)
    g = field_vector(geo)
    assert len(g) == L.N_FIELD
    assert (g[L.G_HALF_LENGTH], g[L.G_HALF_WIDTH], g[L.G_HALF_GOAL], g[L.G_THROW_IN_X],
            g[L.G_THROW_IN_Y], g[L.G_OUT_SHIFT]) == (3.1, 2.2, 0.7, 2.1, 1.9, 0.4)
    assert field_vector(geo) is g  # built once
    with pytest.raises(ValueError, match="read-only"):
        g[0] = 1.0


def test_the_scorer_constants_hold_each_figure_at_its_position() -> None:
    ctx = dataclasses.replace(make_context(FieldConfig(), RobotConfig(), ModelParams(),
                                           default_kick_table()),
                              v=0.31, omega=1.7, nu1=0.45, t_hold=2.9, mu_max=2.3,
                              mu_max_opp=1.9, sigma_theta=0.11, sigma_theta_opp=0.13, tau=0.5)
    c = ctx.kernel_constants
    assert len(c) == L.N_CONSTS
    got = {name: float(c[getattr(L, name)]) for name in (
        "C_V", "C_OMEGA", "C_NU1", "C_T_HOLD", "C_HALF_LENGTH", "C_HALF_GOAL", "C_MU_MAX",
        "C_MU_MAX_OPP", "C_SIGMA", "C_SIGMA_OPP", "C_TAU_MU", "C_TAU_MU_OPP")}
    assert got == {"C_V": 0.31, "C_OMEGA": 1.7, "C_NU1": 0.45, "C_T_HOLD": 2.9,
                   "C_HALF_LENGTH": ctx.geo.half_length, "C_HALF_GOAL": ctx.geo.half_goal,
                   "C_MU_MAX": 2.3, "C_MU_MAX_OPP": 1.9, "C_SIGMA": 0.11, "C_SIGMA_OPP": 0.13,
                   "C_TAU_MU": 0.5 * 2.3, "C_TAU_MU_OPP": 0.5 * 1.9}
    assert ctx.kernel_constants is c
    with pytest.raises(ValueError, match="read-only"):
        c[0] = 1.0
    # another context (dataclasses.replace builds a new object) has its own
    other = dataclasses.replace(ctx, v=0.5)
    assert other.kernel_constants[L.C_V] == 0.5 and c[L.C_V] == 0.31


def test_the_kick_tables_longest_kick_and_filter_keys() -> None:
    kicks = KickArrays(("a", "b", "c"), np.array([1.0, 2.5, 0.5]), np.zeros(3),
                       np.array([0.1, 0.2, 0.3]), np.array([0.05, 0.4, 0.05]))
    assert kicks.longest == 2.5 and isinstance(kicks.longest, float)
    assert kicks.sigma_keys == ((0.1, 0.2, 0.3), (0.05, 0.4, 0.05))
