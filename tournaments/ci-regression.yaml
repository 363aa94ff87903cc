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
# simulator or a strategy changes on purpose. The GSS–MC-priority bounds were set by hand (halving
# a run's figures) and are being re-measured; re-derive them with
#     gss power /tmp/pilot --detect 0.5 --pairing 1
# About 194 matches: four to five minutes on two cores.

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
  - teams: [GSS, MC-priority]
    matches: 20                    # 10 seeds × 2 ends: the margin is wide
    expect:
      min_mean_goal_diff: 3.5      # measured +7.30, 95% interval [+6.31, +8.29]
      min_win_rate: 0.8            # measured 1.00 (20-0-0)
      max_p_value: 0.05            # measured 0.002 (Wilcoxon, 10 seeds)

matches: 64                        # per pairing unless it says otherwise
paired: true
seed: 5

match:
  half_length_s: 300               # 2 × 5 min: half a match, twice the seeds
  halves: 2

out: results/ci-regression
