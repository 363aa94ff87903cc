# Referee rules after the RoboCup 2006 Four-Legged League (../shared/spec/rules.md).
# Each rule can be switched off for experiments.
goals: true
ball_out: true
out_shift_m: 1.0                # side-line out: replaced 1 m towards the last toucher's own goal
step_back_m: 0.30               # robots closer than this to a replaced ball step back
holding: true
hold_limit_s: 3.0               # T_hold: longest a robot may hold the ball
hold_cooldown_s: 1.0            # after a holding call the robot may not take the ball for this long
illegal_defender: true
illegal_defender_penalty_s: 30.0  # a field player in its own penalty area is removed this long
