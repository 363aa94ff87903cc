# CI regression of win margins: short matches, many seeds, and bounds that the
# current strategies clear with margin. `.ci/run` plays it; a change that makes GSS's
# margin regress fails CI with exit code 1 and names the bound:
#
#     gss tournament tournaments/ci-regression.yaml --out "$tmp" --json
#
# About two minutes on two cores (measured: 102 s wall, 2 workers on a busy machine).
# The bounds sit at roughly half of what was measured (the numbers beside them), so
# noise alone does not fail the build but a real regression does. Re-measure and move
# them when the simulator or a strategy changes on purpose.

name: CI regression

teams:
  - name: GSS
    strategy: gss
  - name: Greedy
    strategy: greedy
  - name: MC-priority
    strategy: mc-priority

pairings:
  - teams: [GSS, Greedy]
    expect:
      min_mean_goal_diff: 0.5      # measured +0.97 (38-13-13)
      min_goal_diff_ci_low: 0.0    # the 95% interval (t) must lie above zero: [+0.53, +1.41]
      max_p_value: 0.05            # Wilcoxon signed-rank over the 32 seeds: 0.0003
  - teams: [GSS, MC-priority]
    matches: 20                    # 10 seeds × 2 ends: the margin is wide
    expect:
      min_mean_goal_diff: 3.5      # measured +7.30, 95% interval [+6.31, +8.29]
      min_win_rate: 0.8            # measured 1.00 (20-0-0)
      max_p_value: 0.05            # measured 0.002 (Wilcoxon, 10 seeds)

matches: 64                        # per pairing unless it says otherwise: 32 seeds × 2 ends
paired: true
seed: 5

match:
  half_length_s: 300               # 2 × 5 min: half a match, twice the seeds
  halves: 2

out: results/ci-regression
