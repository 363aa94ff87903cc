"""Strategy code that raised or tried to exit, as one line naming the team and when."""

from __future__ import annotations

import traceback
from pathlib import Path

from gsscli.errors import StrategyCrash
from gsscli.sim.config import MatchConfig

__all__ = ["crash", "what_it_did"]


def what_it_did(exc: BaseException) -> str:
    """Describe ``exc``: ``called sys.exit(0)``, ``raised ValueError: boom (plugin.py:12)``."""
    if isinstance(exc, SystemExit):
        return "called sys.exit()" if exc.code is None else f"called sys.exit({exc.code!r})"
    text = str(exc).strip().splitlines()
    what = f"raised {type(exc).__name__}" + (f": {text[0][:200]}" if text else "")
    frames = traceback.extract_tb(exc.__traceback__)
    if frames:
        where = frames[-1]
        what += f" ({Path(where.filename).name}:{where.lineno})"
    return what


def crash(cfg: MatchConfig, team: int, when: str, exc: BaseException | str) -> StrategyCrash:
    """Strategy code of ``team`` raised ``exc`` (or tried to exit): one line saying so."""
    t = cfg.teams[team]
    what = exc if isinstance(exc, str) else what_it_did(exc)
    return StrategyCrash(f"strategy '{t.strategy.name}' (team {t.name}) {what} {when}")
