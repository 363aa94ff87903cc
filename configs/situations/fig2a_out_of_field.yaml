# The paper's Fig. 2a — a defensive situation. Our defender holds the ball in our
# half, right by the right-hand side line, and is blocked by two opponents; a
# teammate stands close to where the referee would put the ball back.
# Expected choice (as in the paper): kick the ball OUT over the side line — the
# referee replaces it 1 m towards our goal on the throw-in line, where our
# partner is closest — rather than a risky pass back to the goalkeeper.
name: fig2a-out-of-field
ball: {x: -0.30, y: -1.55}
own:
  - {x: -2.45, y: -0.10, theta_deg: 0}     # goalkeeper
  - {x: -0.30, y: -1.43, theta_deg: -90}   # defender holding the ball, facing the side line
  - {x: -1.40, y: -1.25, theta_deg: 0}     # partner, close to the throw-in spot
  - {x: 1.00, y: 0.60, theta_deg: 0}
opponents:
  - {x: 2.45, y: 0.00, theta_deg: 180}     # goalkeeper
  - {x: -0.02, y: -1.35, theta_deg: 200}   # blocker ahead
  - {x: -0.45, y: -1.10, theta_deg: 290}   # blocker inside
  - {x: 0.40, y: 0.30, theta_deg: 200}
holder: 1
held_s: 0.0
