# `mc-priority`: Monte Carlo kick selection over prioritised objectives — a
# reconstruction of the "probabilistic kick selection" of the paper's reference [1]
# (spec/baselines.md, second reading; which choices are ours: docs/baselines.md).
# These are its built-in defaults; a match config can name this file as a team's
# strategy,
#
#     teams:
#       - name: MC
#         strategy: mc_priority.yaml      # relative to the match config
#
# or write the same block inline: strategy: {strategy: mc-priority, pass_threshold: 0.7}

strategy: mc-priority

# Candidates: every kick of the team's table × n_dir headings evenly spaced around
# the circle (heading 0 faces the opposite goal line), plus, with `aimed`, the
# headings that send the kick's mean direction at the opposite goal's centre, at the
# centre ± W/4, at each field teammate and at each one lead_m up the field. A heading
# the robot cannot turn to within the remaining holding time is dropped.
n_dir: 16
aimed: true
lead_m: 0.5

# Monte Carlo samples of each candidate's outcome, r ~ N(μ_r, σ_r²),
# θ ~ N(μ_θ, σ_θ²) relative to the kicking heading, through the goal and rep() rules.
n_samples: 64

# Per sample: safe = no opponent centre within intercept_radius_m (m) of the roll;
# gain = the stop point at least min_gain_m (m) further up the field than the ball.
# A pass (self-pass) is safe, gains, and a receiver (the kicker) reaches the stop
# point (eq. 8 time) at least pass_margin_s (s) before every opponent. Receivers:
# `field` players other than the kicker, or `all` teammates (the goalkeeper too).
intercept_radius_m: 0.2
min_gain_m: 0.5
pass_margin_s: 0.5
receivers: field

# Priority: shoot with the best P(goal) if it reaches shoot_threshold; else, among
# the candidates whose P(pass) reaches pass_threshold, the best by rank_by (`value`:
# the mean stop x, a goal L/2 + 1, an own goal −L/2 − 5; or `probability`); else the
# same with P(self-pass) and self_pass_threshold; else clear by clear_by (`value`: the
# highest mean value; `line`: the highest P(x > −L/6, not an own goal)).
#
# The thresholds are TUNED, then frozen: `gss tournament tournaments/tune-mc-priority.yaml`
# (base seed 7101, training seeds only; 6 candidate sets × 24 matches vs greedy,
# 12 seeds × 2 ends, 2 × 300 s). Mean goal difference vs greedy a match (W-D-L):
#   shoot/pass/self 0.50/0.60/0.60  +0.58 (15-3-6)   <- chosen (highest)
#                   0.35/0.60/0.60  +0.46 (12-4-8)      the spec's starting values
#                   0.35/0.40/0.40  +0.42 (13-3-8)
#                   0.20/0.40/0.40  +0.25 (11-6-7)
#                   0.20/0.60/0.60  −0.25 (11-2-11)
#                   0.35/0.80/0.80  −0.46 (8-4-12)
# Every 95% interval is about ±1 goal wide: the top four are not told apart by this
# run; the rule fixed before it (highest mean, ties within 0.1 to the starting values)
# picked 0.50/0.60/0.60. Results elsewhere come from other base seeds.
shoot_threshold: 0.5
pass_threshold: 0.6
self_pass_threshold: 0.6
rank_by: value
clear_by: value

# Not in the spec, off by default: count a pass only when the ball stops ahead of
# b0 (greater x). The second reading's min_gain_m already requires more.
pass_ahead: false

# The first reading (before the second): aimed: false, intercept_radius_m: 0,
# min_gain_m: null, rank_by: probability, receivers: all, clear_by: line (thresholds
# 0.5 / 0.6 / 0.6) — tournaments/table1-first-reading.yaml plays it.
