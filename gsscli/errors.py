"""Every error gsscli raises on purpose, under one root, and the exit code of each.

The CLI maps an error to its exit code here and nowhere else
(:func:`exit_code`); the library raises, the CLI prints. A bug is allowed to raise
anything else (and gives a traceback).

========================  ====  =============================================
class                     exit  meaning
========================  ====  =============================================
:class:`ConfigError`      2     a user's file or value is wrong (``file:line:col``)
:class:`StrategyError`    2     a strategy name or plug-in cannot be used
:class:`LogFormatError`   2     a file gsscli reads back is not what it wrote
:class:`BudgetError`      2     work beyond a stated time or memory budget
:class:`ExpectationFailed` 1    a tournament's ``expect:`` was not met
:class:`StrategyCrash`    3     strategy code raised or tried to exit mid-match
:class:`InvariantError`   3     the simulation reached a forbidden state (a bug)
========================  ====  =============================================
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

__all__ = [
    "EXIT_BAD_INPUT", "EXIT_CRASH", "EXIT_EXPECTATION", "EXIT_INTERRUPTED",
    "BudgetError", "ConfigError", "ExpectationFailed", "GssError", "InvariantError",
    "LogFormatError", "StopFromOutside", "StrategyCrash", "StrategyError", "UserInterrupt",
    "exit_code",
]

EXIT_EXPECTATION = 1
EXIT_BAD_INPUT = 2
EXIT_CRASH = 3
EXIT_INTERRUPTED = 130


class GssError(Exception):
    """The root of every error gsscli raises on purpose."""

    exit_code = EXIT_CRASH


class ConfigError(GssError):
    """A problem in a user's file: complete human-readable ``lines`` and the ``path``."""

    exit_code = EXIT_BAD_INPUT

    def __init__(self, lines: str | Sequence[str], path: str | Path | None = None) -> None:
        self.lines: list[str] = [lines] if isinstance(lines, str) else list(lines)
        self.path: str | None = None if path is None else str(path)
        super().__init__("\n".join(self.lines))

    def __reduce__(self) -> tuple[type[ConfigError], tuple[list[str], str | None]]:
        # Tournament workers send errors across processes; keep lines and path.
        return (type(self), (self.lines, self.path))


class StrategyError(ConfigError):
    """A strategy name or plug-in reference that cannot be used (user error)."""


class LogFormatError(ConfigError):
    """A file gsscli reads back (log, results, manifest) is not one it can read."""


class BudgetError(ConfigError):
    """Work whose estimated memory or time is beyond the budget the user allowed."""


class ExpectationFailed(GssError):
    """A tournament's ``expect:`` block was not met (the CI regression verdict)."""

    exit_code = EXIT_EXPECTATION


class StrategyCrash(GssError):
    """Strategy code raised, or tried to exit the process, in the middle of a match."""

    exit_code = EXIT_CRASH


class InvariantError(GssError, AssertionError):
    """The simulation reached a state the rules forbid (a simulator bug)."""

    exit_code = EXIT_CRASH


class StopFromOutside(BaseException):
    """A stop that comes from outside strategy code.

    A signal handler of gsscli, or a match timeout. The simulator's guard around
    strategy code lets it through; every other BaseException raised there becomes
    :class:`StrategyCrash`.
    """


class UserInterrupt(StopFromOutside, KeyboardInterrupt):
    """Ctrl-C, SIGTERM or SIGHUP delivered to gsscli (exit 130).

    As opposed to a KeyboardInterrupt that strategy code raised itself.
    """


def exit_code(err: BaseException) -> int:
    """Return the process exit code for ``err`` (3 for anything not raised on purpose)."""
    if isinstance(err, KeyboardInterrupt):
        return EXIT_INTERRUPTED
    return err.exit_code if isinstance(err, GssError) else EXIT_CRASH
