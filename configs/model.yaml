# Constants of the GSS model and the decision map. The defaults are the paper's.
nu1_hz: 0.3                     # ν1, eq. 13
nu2_hz: 0.12                    # ν2, dribbling-time punishment, eq. 21
tau_s: 0.3                      # τ, eq. 16
hold_time_s: 3.0                # T_hold, eqs. 12 and 21
block_radius_m: 0.15            # an opponent centre this close to a kick path blocks it
avoid_step_deg: 5.0             # obstacle-avoiding axis search: ±δ, ±2δ, ...
avoid_max_deg: 90.0             # ... up to ±90°
grid_radii: 24                  # n_r: radii of the polar decision map
grid_headings: 48               # n_θ: headings of the polar decision map
filter: gaussian                # eq. 18: gaussian (polar low-pass) or montecarlo
mc_samples: 64                  # samples per point for the montecarlo filter
mc_seed: 0                      # seed of the montecarlo filter in `gss decide`
