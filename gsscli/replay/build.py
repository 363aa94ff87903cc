"""Write a replay: one self-contained HTML file (viewer script, style and data inline).

The file loads nothing from anywhere: no network, no CDN, no other file. The data
sit in a ``<script type="application/json" id="replay-data">`` block (the document
of :mod:`gsscli.replay.encode`); the viewer (``assets/viewer.js``, ``viewer.css``,
``template.html``, package data) reads it from there.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping
from importlib import resources
from pathlib import Path
from typing import Any

from gsscli.configs.models import KickTable
from gsscli.replay.encode import LogFormatError, encode_replay
from gsscli.sim.log import EventSink, read_log
from gsscli.strategies.base import Strategy

_MARKERS = ("/*__CSS__*/", "/*__JS__*/", "__DATA__")


def _asset(name: str) -> str:
    return (resources.files("gsscli.replay") / "assets" / name).read_text(encoding="utf-8")


def _json_for_script(doc: Mapping[str, Any]) -> str:
    r"""Return JSON that cannot end its ``<script>`` element early (``<`` → ``\u003c``)."""
    text = json.dumps(doc, separators=(",", ":"), allow_nan=False, ensure_ascii=False)
    return text.replace("<", "\\u003c").replace("\u2028", "\\u2028").replace("\u2029", "\\u2029")


def _html_text(s: str) -> str:
    return s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def render_html(doc: Mapping[str, Any]) -> str:
    """Build the replay page for a replay document (:func:`~gsscli.replay.encode.encode_replay`)."""
    page = _asset("template.html")
    css, js = _asset("viewer.css"), _asset("viewer.js")
    # A broken template or asset is a bug, not a user error.
    if any(page.count(m) != 1 for m in _MARKERS):
        raise RuntimeError(f"replay template: each of {_MARKERS} must occur once")
    if any(m in css or m in js for m in (*_MARKERS, "__TITLE__")):
        raise RuntimeError("replay assets must not contain the template's markers")
    if "</script" in js.lower() or "</style" in css.lower():
        raise RuntimeError("replay assets must not close their own element")
    page = page.replace("/*__CSS__*/", css).replace("/*__JS__*/", js)
    page = page.replace("__TITLE__", _html_text(str(doc.get("title", "match replay"))))
    # The data go in last, so that nothing inside them is taken for a marker.
    return page.replace("__DATA__", _json_for_script(doc))


def _records(log: str | Path | Iterable[Mapping[str, Any]]
             ) -> tuple[Mapping[str, Any], list[Mapping[str, Any]]]:
    if isinstance(log, str | Path):
        # Bounded and checked (size, line length, nesting, regular file, header):
        # every problem is a LogFormatError naming the file.
        header, rest = read_log(log)
        return header, list(rest)
    records = list(log)
    if not records:
        raise LogFormatError("the log is empty")
    return records[0], records[1:]


def build_replay(log: str | Path | Iterable[Mapping[str, Any]], out: str | Path,
                 title: str | None = None,
                 kick_tables: Mapping[str, KickTable] | None = None,
                 strategies: Mapping[str, type[Strategy]] | None = None) -> Path:
    """Write the HTML replay of a match log.

    Parameters
    ----------
    log : a JSON Lines log file (``gss match --log``; schema in :mod:`gsscli.sim.log`)
        or its records in order, header first (e.g. ``MemoryLog().records``).
    out : the HTML file to write.
    title : the page's title (default: the teams, strategies and seed).
    kick_tables : the teams' kick tables by team name, when the log's header lacks
        them (see :func:`~gsscli.replay.encode.encode_replay`).
    strategies : the teams' strategy classes by team name, which draw their
        decisions; by default looked up by the names in the log (a plug-in file
        reference relative to the log file's folder or the working directory).

    Returns
    -------
    Path
        ``out``.

    Raises
    ------
    ValueError
        (:class:`~gsscli.replay.encode.LogFormatError`) if the log cannot be read as a
        match log.
    OSError
        If ``out`` cannot be written.
    """
    header, records = _records(log)
    if not isinstance(header, Mapping):
        raise LogFormatError("not a match log: the first record is not an object")
    base_dir = Path(log).parent if isinstance(log, str | Path) else None
    doc = encode_replay(header, records, title=title, kick_tables=kick_tables,
                        strategies=strategies, base_dir=base_dir)
    path = Path(out)
    path.write_text(render_html(doc), encoding="utf-8")
    return path


class ReplayRecorder:
    """An event sink that keeps a match's records for a replay.

    It passes each one on to another sink (e.g. the ``--log`` file writer) if given.

    ``play_match(cfg, log=rec, record_decisions=True)`` then ``rec.write(path)``.
    """

    def __init__(self, then: EventSink | None = None) -> None:
        self.records: list[dict[str, Any]] = []
        self._then = then

    def emit(self, record: dict[str, Any]) -> None:
        """Keep ``record`` and pass it on."""
        self.records.append(record)
        if self._then is not None:
            self._then.emit(record)

    def write(self, out: str | Path, title: str | None = None,
              kick_tables: Mapping[str, KickTable] | None = None,
              strategies: Mapping[str, type[Strategy]] | None = None) -> Path:
        """Write the replay of the records so far (:func:`build_replay`)."""
        return build_replay(self.records, out, title=title, kick_tables=kick_tables,
                            strategies=strategies)
