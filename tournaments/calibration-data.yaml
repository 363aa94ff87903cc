# The data of docs/calibration.md: every built-in strategy against every other in
# full-length matches, each match's decisions logged (results/calibration-data/logs/).
# gss calibrate and gss fit-model split these 48 matches by match (docs/calibration.md).
#
#     gss tournament tournaments/calibration-data.yaml --workers 2
#     gss calibrate results/calibration-data --json --plot reliability.png
#     gss fit-model results/calibration-data -o configs/fitted_model.yaml
#
# 6 pairings × 8 matches = 48 matches (4 seeds a pairing, each with ends swapped),
# a few minutes on 2 cores.

name: Calibration data

teams:
  - {name: GSS, strategy: gss}
  - {name: MC-priority, strategy: mc-priority}
  - {name: Greedy, strategy: greedy}
  - {name: Random, strategy: random}

round_robin: true
matches: 8
paired: true
seed: 1600

match:
  half_length_s: 600
  halves: 2

log: {decisions: true}

out: results/calibration-data
