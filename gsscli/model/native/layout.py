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
# The constants vector of the mc-priority kernel (mc_priority_kernel), by position: eq. 8's
# v_R and ω_R, the intercept radius, the pass margin, the kicker's distance behind the ball
# after the kick, min_gain (read only if M_HAS_GAIN is 1), the pass_ahead flag (0 or 1)
# and the clear line's x.
(M_V, M_OMEGA, M_RADIUS, M_MARGIN, M_REACH, M_MIN_GAIN, M_HAS_GAIN, M_PASS_AHEAD,
 M_CLEAR_X) = range(9)
N_MC = 9
# Rows of the kick table argument of the mc-priority kernel: (4, K).
K_MU_R, K_SIGMA_R, K_MU_THETA, K_SIGMA_THETA = range(4)
N_KICK_ROWS = 4
# Columns of its per-opponent scratch (m, 8): the opponent relative to b0, its distance
# and bearing from b0, the half-angle of its cone, close to b0 (0/1), near the current
# candidate's rolls (0/1), and the distance term of its eq. 8 time to the current sample.
O_RX, O_RY, O_RHO, O_BEARING, O_HALF_CONE, O_CLOSE, O_NEAR, O_LB = range(8)
N_OPP_COLS = 8
# Rows of its per-sample scratch (3, N): r, the roll angle, the value.
W_R, W_ANG, W_VALUE = range(3)
N_WORK = 3
