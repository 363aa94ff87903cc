# Does learning the constants help the player? GSS with the constants fitted by
#
#     gss fit-model results/calibration-data -o configs/fitted_model.yaml
#
# (ν1, ν2, τ; values copied below) against GSS with the paper's, in 40 full-length
# matches (20 seeds, ends swapped). The base seed 4242 is not the calibration data's
# (1600): these matches' seeds were never seen by the fit. Both teams use the same
# base behaviour and kick table; only the model constants of the ball holder differ.
#
#     gss tournament tournaments/fitted-vs-paper.yaml --workers 2
#     gss report results/fitted-vs-paper

name: Fitted vs paper constants

teams:
  - name: GSS-fitted
    strategy:
      strategy: fitted_gss.py:FittedGSS   # the GSS strategy with a team's own constants
      nu1_hz: 0.0515537                   # configs/fitted_model.yaml
      nu2_hz: 0.26565
      tau_s: 0.000250468
  - name: GSS-paper
    strategy: gss                         # ν1 0.3 Hz, ν2 0.12 Hz, τ 0.3 s

pairings:
  - [GSS-fitted, GSS-paper]    # no expectation: the measured result is in README
                               # ("Calibration"): fitted loses, -1.70 goals a match

matches: 40
paired: true
seed: 4242

match:
  half_length_s: 600
  halves: 2

out: results/fitted-vs-paper
