"""The layout of the scorer kernel's arrays, shared by the kernel and its callers.

Its own module, without Numba, so that :mod:`gsscli.model.scoring` can read the
rows of the result block without importing the kernel's source.
"""

from __future__ import annotations

# Rows of the result block (ROWS, 2, N): the own team's term in column 0, the opponents' in 1.
CATCH, FREE, ALIGN, OPENING, GIVEN_CATCH, AFTER_RIVAL, P_TEAM, P_CATCH, GSS = range(9)
ROWS = 9
# The constants vector of the scorer kernel, by position.
(C_V, C_OMEGA, C_NU1, C_T_HOLD, C_HALF_LENGTH, C_HALF_GOAL, C_MU_MAX, C_MU_MAX_OPP,
 C_SIGMA, C_SIGMA_OPP, C_TAU_MU, C_TAU_MU_OPP) = range(12)
N_CONSTS = 12
# The field vector of the rules kernels, by position.
G_HALF_LENGTH, G_HALF_WIDTH, G_HALF_GOAL, G_THROW_IN_X, G_THROW_IN_Y, G_OUT_SHIFT = range(6)
N_FIELD = 6
