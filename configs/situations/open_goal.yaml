# Open goal: our striker holds the ball 0.75 m in front of the opponents' goal,
# facing it; their goalkeeper has strayed to the far post side and the field
# players are far behind. Expected choice: a shot on goal (the target crosses the
# goal line between the posts, value 1).
name: open-goal
ball: {x: 1.95, y: 0.05}
own:
  - {x: -2.40, y: 0.00, theta_deg: 0}     # goalkeeper
  - {x: 1.85, y: 0.05, theta_deg: 0}      # striker, holding the ball
  - {x: 0.20, y: -1.00, theta_deg: 30}
  - {x: -1.00, y: 0.80, theta_deg: 0}
opponents:
  - {x: 2.40, y: 0.85, theta_deg: 180}    # goalkeeper, off its line
  - {x: 1.20, y: 0.45, theta_deg: -30}   # chasing defender
  - {x: -0.60, y: -0.70, theta_deg: 180}
  - {x: -1.50, y: 0.10, theta_deg: 180}
holder: 1
held_s: 0.0
kicks: ../../kick_tables/aibo_ers7.yaml
