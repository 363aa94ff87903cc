# Table 1 of Guerrero, Ruiz-del-Solar & Díaz, "Probabilistic Decision Making in Robot
# Soccer" (RoboCup 2007): 10 simulated matches between a team running the GSS strategy
# and one running "the decision making system proposed in [1] (probabilistic kick
# selection)"; the GSS team won all 10, with a mean goal difference of 8.5. Reference
# [1] could not be found: `mc-priority` is our reconstruction of it from the paper's
# description (spec/baselines.md). THIS FILE plays the FIRST reading of it (fixed
# headings, passes valued by probability alone, the goalkeeper a receiver, any stop
# past −L/6 a clearance; thresholds 0.5 / 0.6 / 0.6), which loses even to `greedy`:
# the straw man that GSS beat by +16 before the second reading. Same teams' names and
# base seed as tournaments/paper-table1.yaml, hence the same match seeds.
#
#     gss tournament tournaments/table1-first-reading.yaml
#     gss report results/table1-first-reading
#
# Design: 10 independent seeds with ends alternating (`paired: false`), not 5 seeds
# × 2 ends. Both are 10 matches, but the paired design has 5 units, and the sign test
# over 5 units can never go below p = 2 · 0.5⁵ = 0.0625 however clearly one side wins;
# 10 units allow the Wilcoxon signed-rank test, down to p = 2 · 0.5¹⁰ ≈ 0.002.

name: Table 1 — GSS vs mc-priority, first reading

teams:
  # Team A: its score goes first, as in the paper's table.
  - name: GSS
    strategy: gss            # the decision map of the paper (sec. 3.4), default params
  - name: MC-priority
    strategy: {strategy: mc-priority, aimed: false, intercept_radius_m: 0,
               min_gain_m: null, rank_by: probability, receivers: all, clear_by: line,
               shoot_threshold: 0.5, pass_threshold: 0.6, self_pass_threshold: 0.6}

pairings:
  - teams: [GSS, MC-priority]

matches: 10
paired: false                # 10 seeds; match m has A attacking −x first when m is odd
seed: 2007                   # every match's seed derives from this (see results.jsonl)

match:                       # everything of a match config except the teams
  half_length_s: 600         # full length: 2 halves of 10 minutes
  halves: 2

out: results/table1-first-reading    # relative to the working directory
