# Field geometry: RoboCup 2006 Four-Legged League (see ../shared/spec/rules.md).
# All lengths in metres. Origin at the centre spot, +x towards the goal the team attacks.
length_m: 5.40                  # between the goal lines
width_m: 3.60                   # between the side lines
border_side_m: 0.20             # carpet beyond each side line
border_end_m: 0.30              # carpet behind each goal line
goal_width_m: 0.80              # between the posts
goal_depth_m: 0.30
penalty_area_width_m: 1.30      # along y
penalty_area_depth_m: 0.65      # along x, from the goal line
centre_circle_diameter_m: 0.36
throw_in_inset_m: 0.40          # throw-in lines lie this far inside the side lines
throw_in_end_margin_m: 1.00     # throw-in lines end this far from the goal lines
ball_radius_m: 0.042
