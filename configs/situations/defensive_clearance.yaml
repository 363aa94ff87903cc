# A defensive clearance. Our defender has won the ball just outside our penalty
# area with three opponents closing in; our other field players are up the field.
# Expected choice: clear — a long kick that takes the ball out of our defensive
# third (x > −L/6 = −0.90 m), away from our goal, not a short pass near the box.
name: defensive-clearance
ball: {x: -1.85, y: 0.35}
own:
  - {x: -2.50, y: 0.00, theta_deg: 0}      # goalkeeper
  - {x: -1.95, y: 0.35, theta_deg: 10}     # defender holding the ball
  - {x: 0.40, y: 1.10, theta_deg: 180}
  - {x: 0.20, y: -1.00, theta_deg: 180}
opponents:
  - {x: 2.45, y: 0.00, theta_deg: 180}     # goalkeeper
  - {x: -1.45, y: 0.55, theta_deg: 200}    # pressing from the front
  - {x: -1.60, y: -0.05, theta_deg: 150}   # pressing from the inside
  - {x: -1.00, y: 0.20, theta_deg: 180}
holder: 1
held_s: 0.0
