"""Read back the JSON and JSON Lines files gsscli wrote, trusting none of them.

Results (``results.jsonl``), manifests, summaries and match logs are the tool's own
output, but a user may point a path anywhere (a symlink to ``/dev/zero``, a folder,
a FIFO) or edit a file by hand. Each is read as configs are (:mod:`.reader`): under
stated limits, failing fast with a :class:`~gsscli.errors.LogFormatError` whose lines
read ``file:line: message``.

- Only regular files are read: the path is stat-ed before it is opened (opened
  non-blocking, and checked again on the open descriptor), so a device, FIFO,
  socket or folder is refused without reading or waiting.
- Every file kind has a size limit (:data:`RESULTS`, :data:`MANIFEST`,
  :data:`SUMMARY`, :data:`MATCH_LOG`), checked before reading and again while
  reading (a growing file), and a JSON Lines line a length limit; memory stays
  bounded by them.
- Nesting deeper than ``max_depth`` is refused (``json`` itself would recurse
  until a RecursionError).
- ``NaN`` and ``Infinity`` are not JSON and are refused.

A JSON Lines file is read a line at a time. A line gsscli cannot have written
(over-long, too deep, with NUL bytes or invalid UTF-8 — gsscli writes ASCII) makes
the whole file unreadable; a line that is merely not valid JSON is handed to the
caller as a :class:`Line` with a ``problem``, which may skip it. The last line,
when the file does not end with a newline, is a write cut short (a crash): any
problem in it, even NUL bytes or invalid UTF-8, is such a skippable problem.
"""

from __future__ import annotations

import itertools
import json
import math
import os
import stat
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Any

from gsscli.errors import LogFormatError

__all__ = [
    "MANIFEST",
    "MATCH_LOG",
    "MB",
    "RESULTS",
    "SUMMARY",
    "Limits",
    "Line",
    "finite",
    "iter_jsonl",
    "read_json",
]

MB = 1 << 20


@dataclass(frozen=True)
class Limits:
    """How much of a file kind is read.

    ``what`` names the kind in messages; ``max_line_bytes`` bounds a JSON Lines line,
    its newline not counted.
    """

    what: str
    max_bytes: int
    max_line_bytes: int = 1 * MB
    max_depth: int = 64


#: A results line is about 1 kB (``stats`` of both teams), so 512 MB holds some
#: 500,000 matches; a line over 1 MB is not a record.
RESULTS = Limits("results file", 512 * MB)
#: The manifest holds the resolved config (kick tables inlined) and the plan: tens of kB.
MANIFEST = Limits("manifest", 16 * MB)
#: ``summary.json`` lists every match of every pairing (indented): ~200 bytes a match.
SUMMARY = Limits("summary", 256 * MB)
#: A full default match (2 × 600 s, frames at 10 Hz) with ``--decisions`` writes
#: 6.6 MB in 13,119 lines, the longest 8.8 kB (measured): 64 MB is ten such matches.
MATCH_LOG = Limits("match log", 64 * MB)

_KINDS = ((stat.S_ISDIR, "is a directory, not a file"),
          (stat.S_ISCHR, "is a character device (like /dev/zero), not a regular file"),
          (stat.S_ISBLK, "is a block device, not a regular file"),
          (stat.S_ISFIFO, "is a FIFO (named pipe), not a regular file"),
          (stat.S_ISSOCK, "is a socket, not a regular file"))


def _size(n: int) -> str:
    return f"{n // MB} MB" if n >= MB and n % MB == 0 else f"{n} bytes"


def _not_regular(mode: int) -> str:
    for test, message in _KINDS:
        if test(mode):
            return message
    return "is not a regular file"


def _open(path: Path, name: str, limits: Limits, missing_ok: bool) -> IO[bytes] | None:
    """Open ``path`` for reading if it is a regular file within the size limit."""
    def fail(message: str) -> LogFormatError:
        return LogFormatError(f"{name}: {message}", path=name)

    try:
        info = os.stat(path)  # follows symlinks: a link to /dev/zero is a device
        if not stat.S_ISREG(info.st_mode):
            raise fail(_not_regular(info.st_mode))
        # O_NONBLOCK: should a FIFO replace the file after the stat, opening it does
        # not wait for a writer; the fstat below then refuses it.
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_NOCTTY)
    except (FileNotFoundError, NotADirectoryError):
        if missing_ok:
            return None
        raise fail("no such file") from None
    except PermissionError:
        raise fail("cannot read file (permission denied)") from None
    except OSError as exc:
        raise fail(f"cannot read file ({exc.strerror or exc})") from None
    fh = os.fdopen(fd, "rb")
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise fail(_not_regular(info.st_mode))
        if info.st_size > limits.max_bytes:
            raise fail(f"file is too large for a {limits.what} ({info.st_size} bytes; "
                       f"the limit is {_size(limits.max_bytes)})")
    except BaseException:
        fh.close()
        raise
    return fh


def _reject_constant(name: str) -> Any:
    raise ValueError(f"{name} is not a JSON value")


_DECODER = json.JSONDecoder(parse_constant=_reject_constant)


def _too_deep(value: Any, max_depth: int) -> bool:
    """Whether lists and objects nest deeper than ``max_depth`` in ``value`` (no recursion)."""
    stack: list[tuple[Any, int]] = [(value, 1)]
    while stack:
        item, depth = stack.pop()
        children = item.values() if isinstance(item, dict) else item
        if depth > max_depth:
            return True
        stack.extend((c, depth + 1) for c in children if isinstance(c, dict | list))
    return False


class _Invalid(ValueError):
    """Text that is not valid JSON (the caller may skip it): ``msg``, line and column."""

    def __init__(self, msg: str, lineno: int = 1, colno: int = 1) -> None:
        super().__init__(msg)
        self.msg, self.lineno, self.colno = msg, lineno, colno


class _TooDeep(Exception):
    """Lists and objects nested deeper than the limit."""


def _loads(text: str, max_depth: int) -> Any:
    """Parse ``text`` as JSON.

    Raises :class:`_Invalid` if it is not JSON, :class:`_TooDeep` if it nests deeper
    than ``max_depth``.
    """
    try:
        value = _DECODER.decode(text)
    except RecursionError:  # json recurses once a level: far deeper than max_depth
        raise _TooDeep from None
    except json.JSONDecodeError as exc:
        raise _Invalid(exc.msg, exc.lineno, exc.colno) from None
    except ValueError as exc:  # NaN/Infinity, an integer of thousands of digits
        msg = str(exc)
        raise _Invalid("an integer of too many digits" if "digits" in msg else msg) from None
    # Text with no more brackets than max_depth cannot nest deeper: most lines.
    if (text.count("[") + text.count("{") > max_depth and isinstance(value, dict | list)
            and _too_deep(value, max_depth)):
        raise _TooDeep
    return value


def read_json(path: str | Path, limits: Limits, *, missing_ok: bool = False
              ) -> dict[str, Any] | None:
    """Read a file holding one JSON object, within ``limits``.

    Returns
    -------
    dict or None
        The object; None only for a missing file when ``missing_ok``.

    Raises
    ------
    LogFormatError
        ``file[:line]: message`` for a missing (unless ``missing_ok``), unreadable,
        non-regular, over-large, too deeply nested or non-JSON file, or one whose
        value is not an object.
    """
    name = str(path)

    def fail(message: str, line: int | None = None) -> LogFormatError:
        where = name if line is None else f"{name}:{line}"
        return LogFormatError(f"{where}: {message}", path=name)

    fh = _open(Path(path), name, limits, missing_ok)
    if fh is None:
        return None
    try:
        with fh:
            raw = fh.read(limits.max_bytes + 1)
    except OSError as exc:
        raise fail(f"cannot read file ({exc.strerror or exc})") from None
    if len(raw) > limits.max_bytes:
        raise fail(f"file is too large for a {limits.what} (more than "
                   f"{_size(limits.max_bytes)})")
    if (nul := raw.find(b"\0")) >= 0:
        raise fail(f"not a JSON {limits.what} (it contains NUL bytes)",
                   raw.count(b"\n", 0, nul) + 1)
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise fail(f"not a JSON {limits.what} (invalid UTF-8 at byte {exc.start})",
                   raw.count(b"\n", 0, exc.start) + 1) from None
    try:
        value = _loads(text, limits.max_depth)
    except _Invalid as exc:
        raise fail(f"not valid JSON ({exc.msg}); not a {limits.what} gsscli wrote",
                   exc.lineno) from None
    except _TooDeep:
        raise fail(f"nested deeper than {limits.max_depth} levels; not a {limits.what} "
                   "gsscli wrote") from None
    if not isinstance(value, dict):
        raise fail(f"not a {limits.what} (expected a JSON object, found "
                   f"{type(value).__name__})")
    return value


@dataclass(frozen=True)
class Line:
    """One non-blank line of a JSON Lines file.

    ``no`` is its 1-based line number; ``value`` the parsed JSON (None when
    ``problem`` says why it is not valid JSON); ``text`` the line as read;
    ``last_torn`` whether it is a last line without its newline (a cut-short write).
    """

    no: int
    value: Any
    problem: str | None
    text: str
    last_torn: bool


def iter_jsonl(path: str | Path, limits: Limits, *, missing_ok: bool = False
               ) -> Iterator[Line]:
    """Yield the non-blank lines of a JSON Lines file, parsed, within ``limits``.

    A missing file yields nothing when ``missing_ok``.

    Raises
    ------
    LogFormatError
        ``file[:line]: message`` when the file is missing (unless ``missing_ok``),
        unreadable, not a regular file, over its size limit, or holds a line gsscli
        cannot have written (over-long, nested too deep, NUL bytes, invalid UTF-8),
        the cut-short last line excepted (see the module doc).
    """
    name = str(path)
    fh = _open(Path(path), name, limits, missing_ok)
    if fh is None:
        return
    with fh:
        yield from _lines(fh, name, limits)


def _lines(fh: IO[bytes], name: str, limits: Limits) -> Iterator[Line]:
    total = 0
    for no in itertools.count(1):
        raw = _readline(fh, name, limits)
        if not raw:
            return
        total += len(raw)
        if total > limits.max_bytes:
            raise LogFormatError(f"{name}: file is too large for a {limits.what} (more than "
                                 f"{_size(limits.max_bytes)})", path=name)
        line = _parse_line(no, raw, name, limits)
        if line is not None:
            yield line


def _readline(fh: IO[bytes], name: str, limits: Limits) -> bytes:
    """Read one line of at most ``limits.max_line_bytes + 1`` bytes (``b""`` at the end)."""
    try:
        return fh.readline(limits.max_line_bytes + 1)
    except OSError as exc:
        raise LogFormatError(f"{name}: cannot read file ({exc.strerror or exc})",
                             path=name) from None


def _line_error(name: str, no: int, message: str) -> LogFormatError:
    return LogFormatError(f"{name}:{no}: {message}", path=name)


def _parse_line(no: int, raw: bytes, name: str, limits: Limits) -> Line | None:
    """Parse line ``no`` as read, newline included; ``None`` for a blank line.

    Raises
    ------
    LogFormatError
        For a line gsscli cannot have written, unless it is the cut-short last line.
    """
    torn = not raw.endswith(b"\n")
    if torn and len(raw) > limits.max_line_bytes:
        raise _line_error(name, no, f"line is longer than {_size(limits.max_line_bytes)}; "
                          f"not a {limits.what} gsscli wrote")
    if not raw.strip():
        return None
    if b"\0" in raw and not torn:
        raise _line_error(name, no, f"not a text {limits.what} (NUL bytes)")
    try:
        text = raw.decode("utf-8").removesuffix("\n")
    except UnicodeDecodeError as exc:
        if not torn:
            raise _line_error(name, no, f"not a text {limits.what} (invalid UTF-8 at column "
                              f"{exc.start + 1})") from None
        return Line(no, None, "cut short (not UTF-8 text)",
                    raw.decode("utf-8", errors="replace"), True)
    try:
        value = _loads(text, limits.max_depth)
    except _Invalid as exc:
        return Line(no, None, exc.msg, text, torn)
    except _TooDeep:
        raise _line_error(name, no, f"nested deeper than {limits.max_depth} levels; not a "
                          f"{limits.what} gsscli wrote") from None
    return Line(no, value, None, text, torn)


def finite(obj: Any) -> Any:
    """Return ``obj`` with every non-finite float (in dicts, lists, tuples) replaced by None."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: finite(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [finite(v) for v in obj]
    return obj
