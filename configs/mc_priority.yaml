# `mc-priority`: Monte Carlo kick selection over prioritised objectives — a
# reconstruction of the "probabilistic kick selection" of the paper's reference [1]
# (spec/baselines.md; which choices are ours: docs/baselines.md). These are its
# defaults; a match config can name this file as a team's strategy,
#
#     teams:
#       - name: MC
#         strategy: mc_priority.yaml      # relative to the match config
#
# or write the same block inline: strategy: {strategy: mc-priority, pass_threshold: 0.7}

strategy: mc-priority

# Candidates: every kick of the team's table × n_dir headings evenly spaced around
# the circle (heading 0 faces the opposite goal line); a heading that the robot
# cannot turn to within the remaining holding time is dropped.
n_dir: 16

# Monte Carlo samples of each candidate's outcome, r ~ N(μ_r, σ_r²),
# θ ~ N(μ_θ, σ_θ²) relative to the kicking heading, through the goal and rep() rules.
n_samples: 64

# A pass (self-pass) succeeds when a teammate (the kicker itself) reaches the ball's
# final point (eq. 8 time) at least this much before every opponent. Seconds.
pass_margin_s: 0.5

# Priority: shoot if the best P(goal) reaches shoot_threshold; else pass if the best
# P(pass) reaches pass_threshold; else self-pass if the best P(self-pass) reaches
# self_pass_threshold; else clear (x > −L/6, not an own goal) with the best P(clear).
shoot_threshold: 0.5
pass_threshold: 0.6
self_pass_threshold: 0.6

# Not in the spec, off by default: count a pass only when the ball stops ahead of
# b0 (greater x), as a self-pass must. See docs/baselines.md ("What the ladder
# showed") for why it exists and what it changes.
pass_ahead: false
