"""A Gymnasium environment: learn to decide for one team's ball holder (extra ``[gym]``).

>>> import gymnasium as gym
>>> import gsscli.env                      # registers gsscli/Soccer4v4-v0  # doctest: +SKIP
>>> env = gym.make("gsscli/Soccer4v4-v0", opponent="greedy")            # doctest: +SKIP

(``gym.make("gsscli.env:gsscli/Soccer4v4-v0")`` imports this module itself.) The
environment is :class:`gsscli.env.soccer.Soccer4v4Env`; importing this package does
nothing but register it with Gymnasium (the class is imported on ``make``).
"""

from __future__ import annotations

from gymnasium.envs.registration import register

ENV_ID = "gsscli/Soccer4v4-v0"

register(id=ENV_ID, entry_point="gsscli.env.soccer:Soccer4v4Env")

__all__ = ["ENV_ID"]
