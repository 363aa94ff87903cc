"""gsscli — probabilistic decision making for robot soccer.

The Game Situation Score (GSS) and decision map of Guerrero, Ruiz-del-Solar & Díaz,
"Probabilistic Decision Making in Robot Soccer" (RoboCup 2007), a 4 vs 4 kinematic
simulator with a referee, and statistical tournaments between strategies.
"""

__version__ = "0.1.0"
