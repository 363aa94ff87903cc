# Model constants fitted by `gss fit-model` (maximum likelihood of the next goal
# within H = 30 s; docs/calibration.md). Anything not set is the paper's.
# Data: /tmp/i16/calib-data; 16794 training decisions from 16 units,
# 8548 held-out decisions. Intervals: 95% bootstrap over matches (50 refits).
# Held-out log loss 3.8027 (paper) -> 1.0655 (fitted); Brier p_own 0.1706 -> 0.1257,
# p_opp 0.1969 -> 0.1662 (the fitted Brier includes the ν2·t_d shift).
nu1_hz: 0.0515537     # paper 0.3; 95% [0.02997, 0.09684]
tau_s: 0.000250468   # paper 0.3; 95% [6.144e-06, 0.003507]
nu2_hz: 0.26565       # paper 0.12; 95% [0.2348, 0.3389]
