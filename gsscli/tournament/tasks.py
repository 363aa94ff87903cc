"""One match of a tournament as a task: what a worker gets, plays and sends back."""

from __future__ import annotations

import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from gsscli.sim.config import MatchConfig
from gsscli.tournament.folder import now_iso
from gsscli.tournament.plan import MatchSpec
from gsscli.tournament.results import make_record

__all__ = ["LOGS_DIR", "MatchTask", "Record", "log_name", "play_task"]

Record = dict[str, Any]


@dataclass(frozen=True)
class MatchTask:
    """What a worker needs to play one match (picklable).

    ``log``: where to write the match's event log (None: no log); ``decisions``: put
    the strategies' decision records into it.
    """

    spec: MatchSpec
    config: MatchConfig
    log: str | None = None  # keep the match's event log at this path (``log:``)
    decisions: bool = False  # with the log: record the decision data in it
    frames: bool = False  # with the log: write frames too (a replay needs them)


#: Where a results folder keeps match event logs (``log:``).
LOGS_DIR = "logs"


def log_name(pairing: int, match: int) -> str:
    """Return the kept event log of match ``match`` of pairing ``pairing``, in the folder."""
    return f"{LOGS_DIR}/pairing{pairing}-match{match}.jsonl"


def play_task(task: MatchTask) -> Record:
    """Play one match; return its ``results.jsonl`` record (timing under ``timing``)."""
    from gsscli.sim.match import play_match

    start = time.perf_counter()
    if task.log is None:
        result = play_match(task.config, task.spec.seed, swap_ends=task.spec.swap_ends)
    else:
        result = _play_logged(task, play_match)
    timing = {"wall_s": round(time.perf_counter() - start, 3), "worker": os.getpid(),
              "finished": now_iso()}
    return make_record(task.spec, result.to_dict(), timing)


def _play_logged(task: MatchTask, play_match: Any) -> Any:
    """Play with a log, written beside and renamed into place at the end.

    A log in ``logs/`` is always a whole match.
    """
    from gsscli.sim.config import LogConfig

    assert task.log is not None
    path = Path(task.log)
    path.parent.mkdir(parents=True, exist_ok=True)
    part = path.with_name(path.name + ".part")
    if not task.frames:  # a decisions-only log needs no frames (calibration data)
        config = task.config.model_copy(update={"log": LogConfig(frame_interval_s=0.0)})
    else:
        config = task.config
    result = play_match(config, task.spec.seed, swap_ends=task.spec.swap_ends, log=part,
                        record_decisions=task.decisions)
    os.replace(part, path)
    return result
