# The paper's Fig. 2b — an offensive situation. Our midfielder holds the ball on
# the left wing; a teammate waits on the right, level with the penalty area,
# turned towards the passer, with an opponent on its heels.
# Expected choice (as in the paper): a LEADING pass — to a free point ahead of the
# teammate, towards the goal, which the teammate reaches first and from where it
# faces the goal — preferred over a direct pass to the teammate's feet, where it
# would first have to turn round with the marker arriving.
name: fig2b-leading-pass
ball: {x: 0.43, y: 0.47}
own:
  - {x: -2.45, y: 0.00, theta_deg: 0}      # goalkeeper
  - {x: 0.33, y: 0.40, theta_deg: 35}      # midfielder holding the ball
  - {x: 1.10, y: -0.55, theta_deg: 150}    # receiver, turned towards the passer
  - {x: -1.40, y: -0.90, theta_deg: 0}
opponents:
  - {x: 2.50, y: 0.05, theta_deg: 180}     # goalkeeper
  - {x: 0.80, y: -0.80, theta_deg: 150}    # marking the receiver, from behind
  - {x: 0.75, y: 0.80, theta_deg: 225}     # pressing the midfielder
  - {x: -0.90, y: -0.60, theta_deg: 180}
holder: 1
held_s: 0.0
