# A round robin of the four built-in strategies: every team plays every other in
# 20 full-length matches (10 seeds × 2 ends). The report adds a cross table and
# Bradley–Terry ratings (Elo scale) with their intervals.
#
#     gss tournament tournaments/ladder.yaml
#     gss report results/ladder --format md
#
# 6 pairings × 20 matches = 120 matches: a few minutes on two cores.

name: Strategy ladder

teams:
  - name: GSS
    strategy: gss            # the paper's decision map
  - name: MC-priority
    strategy: mc-priority    # reconstruction of the paper's baseline [1]
  - name: Greedy
    strategy: greedy         # turn to the goal, longest kick
  - name: Random
    strategy: random         # a feasible ball control action at random

round_robin: true            # pairings GSS–MC, GSS–Greedy, ..., the earlier team first

matches: 20                  # per pairing
paired: true                 # each seed twice, ends swapped: 10 seeds per pairing
seed: 2024

match:
  half_length_s: 600
  halves: 2

out: results/ladder
