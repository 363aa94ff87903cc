# CI regression of win margins: short matches, many seeds, and bounds that the
# current strategies clear with margin. `.ci/run` plays it; a change that makes GSS's
# margin regress fails CI with exit code 1 and names the bound:
#
#     gss tournament tournaments/ci-regression.yaml --out "$tmp" --json
#
# The GSS–Greedy length and bound come from a power analysis of a pilot run (the
# previous 32-seed config, seed 5: +0.97 a match, sd 1.22 a seed):
#
#     gss tournament tournaments/ci-regression.yaml --out /tmp/pilot
#     gss power /tmp/pilot --detect 0.5 --pairing 0
#
# i.e. the fewest seeds and the bound with which noise alone fails the build at most
# 1 % of the time and a regression of the margin to half of it fails it at least 90 %
# (by resampling the pilot's seeds; docs/statistics.md). The mean bound does the work:
# every extra bound adds false failures, and here no power. Re-derive when the
# simulator or a strategy changes on purpose. The GSS–MC-priority bounds were re-set
# by hand for the new baseline (issue 11; below); re-derive them with
#     gss power /tmp/pilot --detect 0.5 --pairing 1
# 238 matches in all (174 + 64).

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
    matches: 174                   # 87 seeds × 2 ends (normal approximation: 84 seeds)
    expect:
      # pilot +0.97; noise alone fails it 0.8 % of builds, a fall to +0.48 (half the
      # margin) 91.5 % (gss power, 20,000 simulated tournaments each; the old bounds,
      # 0.5 / ci_low 0 / p 0.05 at 32 seeds, failed 1.2 % and caught only 51 %)
      min_mean_goal_diff: 0.66
      # noise alone fails it 0.0 % of builds at 87 seeds, a halving 1.7 %: it adds
      # almost nothing either way (together with the bound above: 0.6 % / 91.7 %);
      # kept so every pairing must stay significant (Wilcoxon signed-rank)
      max_p_value: 0.05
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

matches: 64                        # per pairing unless it says otherwise
paired: true
seed: 5

match:
  half_length_s: 300               # 2 × 5 min: half a match, twice the seeds
  halves: 2

out: results/ci-regression
