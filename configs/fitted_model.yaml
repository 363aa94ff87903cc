# Model constants fitted by `gss fit-model` (maximum likelihood of the next goal
# within H = 30 s; docs/calibration.md). Anything not set is the paper's.
# Data: results/calibration-data (gss tournament tournaments/calibration-data.yaml); 16080 training decisions from 16 units,
# 7987 held-out decisions. Intervals: 95% bootstrap over matches (50 refits).
# Held-out log loss 3.8249 (paper) -> 0.8549 (fitted); Brier p_own 0.1758 -> 0.1235,
# p_opp 0.1761 -> 0.1045 (the fitted Brier includes the ν2·t_d shift).
nu1_hz: 0.0795723     # paper 0.3; 95% [0.01728, 0.1087]
tau_s: 1.29209e-05   # paper 0.3; 95% [6.144e-06, 0.002333]
nu2_hz: 0.290316      # paper 0.12; 95% [0.1793, 0.3057]
