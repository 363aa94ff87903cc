# A known quirk of the model, kept faithful (see docs/model.md): 1.2 m in front of
# an unguarded goal, with no opponent near, the decision map prefers a soft push
# to a point just ahead (the free ball there scores ~0.93 by eq. 13) over a shot,
# whose filtered value suffers from the part of its spread that ends beside the
# posts and is replaced at the halfway line. Expected choice: soft-forward, ball
# stays in play (compare open_goal.yaml, where the striker is closer and shoots).
name: near-goal-push
ball: {x: 1.55, y: 0.10}
own:
  - {x: -2.40, y: 0.00, theta_deg: 0}     # goalkeeper
  - {x: 1.45, y: 0.10, theta_deg: 0}      # striker, holding the ball
  - {x: 0.20, y: -1.00, theta_deg: 30}
  - {x: -1.00, y: 0.80, theta_deg: 0}
opponents:
  - {x: 2.40, y: 0.85, theta_deg: 180}    # goalkeeper, off its line
  - {x: -0.40, y: 0.60, theta_deg: 180}
  - {x: -0.60, y: -0.70, theta_deg: 180}
  - {x: -1.50, y: 0.10, theta_deg: 180}
holder: 1
held_s: 0.0
