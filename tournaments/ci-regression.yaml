# CI regression of win margins: short matches, many seeds, and bounds that the
# current strategies clear with margin. `.ci/run` plays it; a change that makes GSS's
# margin regress fails CI with exit code 1 and names the bound:
#
#     gss tournament tournaments/ci-regression.yaml --out "$tmp" --json
#
# About two minutes on two cores (measured: 102 s wall, 2 workers on a busy machine)
# before the GSS–MC pairing grew to 64 matches (issue 11); now 128 matches, measured
# 3 min 27 s wall (2 workers, load ~7), exit 0.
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
  # The BASELINE CHANGED (issue 11): these bounds were set against the first reading
  # of mc-priority (measured then, 10 seeds: +7.30 [+6.31, +8.29], 20-0-0, p = 0.002;
  # bounds 3.5 / win rate 0.8 / p 0.05). Against the tuned second reading
  # (spec/baselines.md) the same seeds measure something else. Re-measured: on the
  # first 10 seeds (the old `matches: 20`) 11-4-5, +0.85 [−0.13, +1.83], Wilcoxon
  # p = 0.10, too few seeds to clear p < 0.05 at that margin; so the pairing now plays
  # the file's default 32 seeds × 2 ends (the same base seed; the 10 seeds are its
  # first), measured 35-18-11, goals 90–48, mean +0.66, 95% t-interval [+0.31, +1.00],
  # Wilcoxon p = 0.0004, win rate 0.69. Bounds reset by the rule above (about half of
  # the measured mean; interval above zero; p < 0.05, as for GSS vs Greedy). This is
  # re-calibration to a stronger opponent, not loosening; the statistics issue will
  # derive all bounds from a power analysis.
  - teams: [GSS, MC-priority]
    expect:
      min_mean_goal_diff: 0.3      # measured +0.66 (35-18-11)
      min_goal_diff_ci_low: 0.0    # the 95% interval (t) must lie above zero: [+0.31, +1.00]
      max_p_value: 0.05            # Wilcoxon signed-rank over the 32 seeds: 0.0004

matches: 64                        # per pairing unless it says otherwise: 32 seeds × 2 ends
paired: true
seed: 5

match:
  half_length_s: 300               # 2 × 5 min: half a match, twice the seeds
  halves: 2

out: results/ci-regression
