"""A Gymnasium environment: learn to decide for one team's ball holder (extra ``[gym]``).

>>> import gymnasium as gym
>>> import gsscli.env                      # registers gsscli/Soccer4v4-v0  # doctest: +SKIP
>>> env = gym.make("gsscli/Soccer4v4-v0", opponent="greedy")            # doctest: +SKIP

(``gym.make("gsscli.env:gsscli/Soccer4v4-v0")`` imports this module itself.) The
environment is :class:`gsscli.env.soccer.Soccer4v4Env`; importing this package does
nothing but register it with Gymnasium (the class is imported on ``make``).
"""

from __future__ import annotations

try:
    from gymnasium.envs.registration import register
except ImportError as exc:  # the optional extra
    raise ImportError("gsscli.env needs gymnasium: pip install 'gsscli[gym]'") from exc

ENV_ID = "gsscli/Soccer4v4-v0"

register(id=ENV_ID, entry_point="gsscli.env.soccer:Soccer4v4Env")

__all__ = ["ENV_ID"]
