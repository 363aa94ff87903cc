# Table 1 of Guerrero, Ruiz-del-Solar & Díaz, "Probabilistic Decision Making in Robot
# Soccer" (RoboCup 2007): 10 simulated matches between a team running the GSS strategy
# and one running "the decision making system proposed in [1] (probabilistic kick
# selection)"; the GSS team won all 10, with a mean goal difference of 8.5. Reference
# [1] could not be found: `mc-priority` is our reconstruction of it from the paper's
# description (spec/baselines.md, second reading, thresholds tuned on other seeds by
# tournaments/tune-mc-priority.yaml). Both teams share everything but the strategy.
# Beside it, with the same seeds (same team names, same base seed): the first-reading
# baseline (tournaments/table1-first-reading.yaml) and GSS with its `shoot_margin`
# remedy (tournaments/table1-remedy.yaml). README "Results" has all three.
#
#     gss tournament tournaments/paper-table1.yaml
#     gss report results/paper-table1 --plot table1.png
#
# Design: 10 independent seeds with ends alternating (`paired: false`), not 5 seeds
# × 2 ends. Both are 10 matches, but the paired design has 5 units, and the sign test
# over 5 units can never go below p = 2 · 0.5⁵ = 0.0625 however clearly one side wins;
# 10 units allow the Wilcoxon signed-rank test, down to p = 2 · 0.5¹⁰ ≈ 0.002.

name: Paper Table 1 — GSS vs mc-priority

teams:
  # Team A: its score goes first, as in the paper's table.
  - name: GSS
    strategy: gss            # the decision map of the paper (sec. 3.4), default params
  - name: MC-priority
    strategy: mc-priority    # Monte Carlo kick selection over prioritised objectives,
                             # the tuned second reading (configs/mc_priority.yaml);
                             # its parameters can be set in this block (`gss strategies`)

pairings:
  - teams: [GSS, MC-priority]

matches: 10
paired: false                # 10 seeds; match m has A attacking −x first when m is odd
seed: 2007                   # every match's seed derives from this (see results.jsonl)

match:                       # everything of a match config except the teams
  half_length_s: 600         # full length: 2 halves of 10 minutes
  halves: 2

out: results/paper-table1    # relative to the working directory
