# Kick table for AIBO ERS-7 robots (../shared/spec/kicks.md).
# mu_r / sigma_r: where the ball stops, distance from the robot (m), if it rolls freely;
# mu_theta_deg / sigma_theta_deg: its angle from the robot's heading (degrees, +left).
# Only `forward` rests on a measurement (50 trials of the ERS-7 power kick,
# UT Austin Villa 2007); every other row is an illustrative value, labelled as such.
name: aibo-ers7
source: "forward: 50 measured ERS-7 trials (UT Austin Villa, 2007); the rest illustrative"
kicks:
  - {name: forward,      mu_r: 2.20, mu_theta_deg: 0,   sigma_r: 0.78, sigma_theta_deg: 14.6, status: measured}
  - {name: soft-forward, mu_r: 0.60, mu_theta_deg: 0,   sigma_r: 0.15, sigma_theta_deg: 8,    status: illustrative}
  - {name: head-left,    mu_r: 1.20, mu_theta_deg: 75,  sigma_r: 0.30, sigma_theta_deg: 15,   status: illustrative}
  - {name: head-right,   mu_r: 1.20, mu_theta_deg: -75, sigma_r: 0.30, sigma_theta_deg: 15,   status: illustrative}
  - {name: side-left,    mu_r: 0.70, mu_theta_deg: 90,  sigma_r: 0.15, sigma_theta_deg: 12,   status: illustrative}
  - {name: side-right,   mu_r: 0.70, mu_theta_deg: -90, sigma_r: 0.15, sigma_theta_deg: 12,   status: illustrative}
  - {name: back,         mu_r: 0.90, mu_theta_deg: 180, sigma_r: 0.30, sigma_theta_deg: 20,   status: illustrative}
