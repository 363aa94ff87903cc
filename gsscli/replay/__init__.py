"""Self-contained HTML match replays.

They show the field, the robots, and at every kick the decision the kicker's strategy
evaluated.

:mod:`~gsscli.replay.encode` turns a match event log (:mod:`gsscli.sim.log`) into a
compact replay document (plain JSON data), asking each kick's strategy how its
decision is drawn (:mod:`~gsscli.replay.decisions`); :mod:`~gsscli.replay.build`
writes it, with the viewer's script and style, into one HTML file that needs no
network.
"""

from __future__ import annotations

from gsscli.replay.build import ReplayRecorder, build_replay, render_html
from gsscli.replay.encode import REPLAY_VERSION, LogFormatError, encode_replay

__all__ = ["REPLAY_VERSION", "LogFormatError", "ReplayRecorder", "build_replay", "encode_replay",
           "render_html"]
