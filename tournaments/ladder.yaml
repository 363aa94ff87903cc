# A round robin of the four built-in strategies: every team plays every other in
# 20 full-length matches (10 seeds × 2 ends). The report adds a cross table and
# Bradley–Terry ratings (Elo scale) with their intervals.
#
#     gss tournament tournaments/ladder.yaml --workers 2
#     gss report results/ladder --format md
#
# 6 pairings × 20 matches = 120 matches: about 10 minutes on two busy cores.
# The strength ladder of spec/baselines.md: GSS > mc-priority > greedy > random, each
# step with mean goal difference > 0 and paired p < 0.05. The base seed (90210) was
# never used for tuning (tournaments/tune-mc-priority.yaml uses 7101); mc-priority is
# the tuned second reading (configs/mc_priority.yaml). Results: docs/baselines.md.

name: Strategy ladder

teams:
  - name: GSS
    strategy: gss            # the paper's decision map
  - name: MC-priority
    strategy: mc-priority    # reconstruction of the paper's baseline [1], second
                             # reading with the tuned thresholds
  - name: Greedy
    strategy: greedy         # turn to the goal, longest kick
  - name: Random
    strategy: random         # a feasible ball control action at random

round_robin: true            # pairings GSS–MC, GSS–Greedy, ..., the earlier team first

matches: 20                  # per pairing
paired: true                 # each seed twice, ends swapped: 10 seeds per pairing
seed: 90210                  # held out: never used for tuning

match:
  half_length_s: 600
  halves: 2

out: results/ladder
