# Tuning run of the `mc-priority` thresholds (spec/baselines.md, item 5): six
# candidate threshold sets of the second reading, each against `greedy`, on
# TRAINING seeds only. The seeds derive from this file's own base seed (7101), which
# no reported result uses: every README/docs figure comes from other base seeds
# (ladder 90210, Table 1 2007, CI 5).
#
#     gss tournament tournaments/tune-mc-priority.yaml --workers 2
#     gss report results/tune-mc-priority --format md
#
# Shortened for tuning on two shared cores: 2 × 300 s a match (half the full
# length), 12 seeds × 2 ends per candidate = 24 matches, 144 matches in all.
# Choice rule, fixed before the run: the candidate with the highest mean goal
# difference against greedy; a tie within 0.1 goal goes to the spec's starting
# values (shoot 0.35, pass 0.6, self-pass 0.6), then to the higher win rate.
# The candidate names spell shoot / pass / self-pass thresholds in hundredths.

name: Tune mc-priority thresholds (training seeds)

teams:
  - name: Greedy
    strategy: greedy
  - name: MC-35-60-60            # the spec's starting values
    strategy: {strategy: mc-priority, shoot_threshold: 0.35, pass_threshold: 0.6,
               self_pass_threshold: 0.6}
  - name: MC-20-60-60
    strategy: {strategy: mc-priority, shoot_threshold: 0.2, pass_threshold: 0.6,
               self_pass_threshold: 0.6}
  - name: MC-50-60-60
    strategy: {strategy: mc-priority, shoot_threshold: 0.5, pass_threshold: 0.6,
               self_pass_threshold: 0.6}
  - name: MC-35-40-40
    strategy: {strategy: mc-priority, shoot_threshold: 0.35, pass_threshold: 0.4,
               self_pass_threshold: 0.4}
  - name: MC-35-80-80
    strategy: {strategy: mc-priority, shoot_threshold: 0.35, pass_threshold: 0.8,
               self_pass_threshold: 0.8}
  - name: MC-20-40-40
    strategy: {strategy: mc-priority, shoot_threshold: 0.2, pass_threshold: 0.4,
               self_pass_threshold: 0.4}

pairings:
  - teams: [MC-35-60-60, Greedy]
  - teams: [MC-20-60-60, Greedy]
  - teams: [MC-50-60-60, Greedy]
  - teams: [MC-35-40-40, Greedy]
  - teams: [MC-35-80-80, Greedy]
  - teams: [MC-20-40-40, Greedy]

matches: 24                      # per pairing: 12 seeds × 2 ends
paired: true
seed: 7101                       # training seeds: used by this file only

match:
  half_length_s: 300
  halves: 2

out: results/tune-mc-priority
