"""The model core: the Game Situation Score and the decision map.

geometry; rules (rep(), goal crossings); scoring (eqs. 3–16); dribble (eqs. 19–20);
filters (eq. 18); decision (eqs. 17, 21).
"""
