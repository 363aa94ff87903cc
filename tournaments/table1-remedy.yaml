# Table 1 of Guerrero, Ruiz-del-Solar & Díaz, "Probabilistic Decision Making in Robot
# Soccer" (RoboCup 2007): 10 simulated matches between a team running the GSS strategy
# and one running "the decision making system proposed in [1] (probabilistic kick
# selection)"; the GSS team won all 10, with a mean goal difference of 8.5. Reference
# [1] could not be found: `mc-priority` is our reconstruction of it from the paper's
# description (spec/baselines.md, second reading, thresholds tuned on other seeds by
# tournaments/tune-mc-priority.yaml). Both teams share everything but the strategy.
# THIS FILE plays GSS with its `shoot_margin: 0.4` remedy (gsscli/strategies/gss.py:
# shoot whenever a shot scores within 0.4 of the best point) — not the paper's GSS.
# Same teams' names and base seed as tournaments/paper-table1.yaml, hence the same
# match seeds. README "Results" puts it beside the faithful GSS.
#
#     gss tournament tournaments/table1-remedy.yaml
#     gss report results/table1-remedy
#
# Design: 10 independent seeds with ends alternating (`paired: false`), not 5 seeds
# × 2 ends. Both are 10 matches, but the paired design has 5 units, and the sign test
# over 5 units can never go below p = 2 · 0.5⁵ = 0.0625 however clearly one side wins;
# 10 units allow the Wilcoxon signed-rank test, down to p = 2 · 0.5¹⁰ ≈ 0.002.

name: Table 1 — GSS (shoot_margin 0.4) vs mc-priority

teams:
  # Team A: its score goes first, as in the paper's table.
  - name: GSS
    strategy: {strategy: gss, shoot_margin: 0.4}   # the remedy, not the paper's GSS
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

out: results/table1-remedy    # relative to the working directory
