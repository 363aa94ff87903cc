"""A plain ``gss decide FILE...`` without typer: the command's start-up is most of its time.

Typer (with its click) costs ~40 ms to import and to build the command, a fifth of what
``gss decide`` takes from process start to exit. :func:`run` recognises the plain form
of the command line — ``decide``, one or more file names, ``--json``, ``--top N``,
``--plot PNG``, in any order — and runs the very same code typer would call
(:func:`gsscli.cli.situations.decide`) with the values typer would pass. Anything else
— ``--help``, an unknown or malformed option, ``--``, ``--top=N``, a value out of range,
no file, a file typer would refuse, shell completion — returns None and goes to typer,
so that help, usage errors and their exit codes are typer's own. An exception of the
command goes through the same :func:`gsscli.cli.edge.last_resort` and typer's exit
handling as under typer (:func:`_exit`), so the messages and exit codes of errors are
the same too (tests/cli/test_decide_startup.py compares the two).

Two more things of the command line's start and end live here, for the same reason
(the time between a process's start and exit): :func:`forkserver_first` starts a local
``gss tournament``'s forkserver before typer is imported, and :func:`exit_now` ends
every command without the interpreter's teardown.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any


def run(argv: list[str]) -> int | None:
    """Run ``gss decide`` for ``argv`` (``sys.argv[1:]``) and return its exit code.

    None when ``argv`` is not the plain form: the caller hands it to typer.
    """
    if not argv or argv[0] != "decide" or _completing():
        return None
    args = parse_decide(argv[1:])
    if args is None:
        return None
    try:
        _import_quietly()
        from gsscli.cli.situations import decide

        decide(**args)
    except BaseException as exc:  # every way out, as typer would give it
        return _exit(exc)
    return 0


def _import_quietly() -> None:
    """Import what every ``gss decide`` needs with the cyclic garbage collector paused.

    Importing numpy, pydantic and the configs' models allocates ~10⁵ objects and no
    garbage; the collector's passes over them during the imports are ~5 % of the
    start-up. The imported objects are then frozen (left out of later passes).
    """
    import gc

    if not gc.isenabled():
        import gsscli.api
        return
    gc.disable()
    try:
        import gsscli.api  # noqa: F401
    finally:
        gc.freeze()
        gc.enable()


def forkserver_first(argv: list[str]) -> None:
    """Start the tournament workers' forkserver now if ``argv`` is a local ``gss tournament``.

    The forkserver's preload (the simulator, the strategies, the configs' models: ~0.4 s)
    is what a tournament's first match waits for, since the parent's own imports and
    planning take less. Started here, before typer is imported and the command line
    parsed, it begins ~0.15 s earlier (docs/performance.md, "Thirteenth session"). Not
    where :func:`plays_on_local_workers` says no, nor for ``--help`` or shell
    completion. A config that asks for one worker or for Dask starts it for nothing
    (its preload runs beside the command and it exits with it). The command itself
    starts the server as before where this did not (a second start is free).
    """
    if argv[:1] != ["tournament"] or _completing():
        return
    found: dict[str, str | None] = {"--workers": None, "--executor": None, "--scheduler": None}
    plan = False
    tokens = iter(argv[1:])
    for tok in tokens:
        if tok == "--":
            break
        name, eq, value = tok.partition("=")
        if name == "--help":
            return
        plan = plan or name == "--plan"
        if name in found:
            found[name] = (value if eq else next(tokens, "")).strip()
    workers = found["--workers"]
    if plays_on_local_workers(int(workers) if workers and workers.isdigit() else None,
                              found["--executor"], found["--scheduler"], plan):
        from gsscli.tournament import forkserver

        forkserver.start()


def plays_on_local_workers(workers: int | None, executor: str | None,
                           scheduler: str | None, plan: bool) -> bool:
    """Whether ``gss tournament`` with these options may play on local worker processes.

    No for ``--plan``, ``--workers 1`` (it plays in its own process), Dask (``--executor
    dask``, or a ``--scheduler``), or a machine with one core. Its forkserver is started
    where this says yes: first by :func:`forkserver_first`, again by the command.
    """
    return not (plan or workers == 1 or executor == "dask" or scheduler is not None
                or (os.cpu_count() or 1) < 2)


def exit_now(code: int) -> None:
    """End the process with ``code`` as ``sys.exit`` would, without the interpreter's teardown.

    Freeing every module and object at exit is ~15 % of a ``gss decide`` (more than the
    decision itself). What an exit must still do is done here: the ``atexit`` handlers
    run and stdout and stderr are flushed, then :func:`os._exit` ends the process. With
    another thread still running, or a flush that fails (a closed pipe), it is
    ``sys.exit(code)`` after all, and Python's own exit reports it as always.
    """
    import atexit
    import sys
    import threading

    if threading.active_count() > 1:
        sys.exit(code)
    atexit._run_exitfuncs()
    try:
        for stream in (sys.stdout, sys.stderr):
            if stream is not None and not stream.closed:
                stream.flush()
    except BaseException:
        sys.exit(code)
    os._exit(code)


def parse_decide(tokens: list[str]) -> dict[str, Any] | None:
    """Return ``gss decide``'s arguments as typer would pass them, or None if not plain."""
    from gsscli.cli.situations import TOP_MAX

    files: list[Path] = []
    out: dict[str, Any] = {"situations": files, "as_json": False, "plot": None, "top": 3}
    it = iter(tokens)
    for tok in it:
        if tok == "--json":
            out["as_json"] = True
        elif tok in ("--top", "--plot"):
            value = next(it, None)
            if value is None:
                return None
            if tok == "--top":
                if not (value.isascii() and value.isdigit() and int(value) <= TOP_MAX):
                    return None
                out["top"] = int(value)
            else:
                if not _plain_path(value):
                    return None
                out["plot"] = Path(value)
        elif _plain_path(tok):
            files.append(Path(tok))
        else:
            return None
    return out if files else None


def _plain_path(tok: str) -> bool:
    """Whether typer would take ``tok`` as it is for a path: not an option, not refused.

    Typer's path type refuses a path that exists but cannot be read.
    """
    if not tok or tok.startswith("-"):
        return False
    try:
        os.stat(tok)
    except (OSError, ValueError):
        return True
    return os.access(tok, os.R_OK)


def _completing() -> bool:
    """Whether a shell-completion request (``_GSS_COMPLETE=...``) is in the environment."""
    return any(k.startswith("_") and k.endswith("_COMPLETE") and v
               for k, v in os.environ.items())


def _exit(exc: BaseException) -> int:
    """Print what typer prints for ``exc`` raised by the command; return its exit code.

    ``exc`` is raised again inside a command of a throw-away typer app, wrapped in
    :func:`~gsscli.cli.edge.last_resort` as every registered command is, and that app's
    own exit handling (``standalone_mode``) makes the exit code.
    """
    import typer

    from gsscli.cli.edge import last_resort

    app = typer.Typer(add_completion=False, pretty_exceptions_enable=False)

    def decide() -> None:
        raise exc

    app.command()(last_resort(decide))
    try:
        typer.main.get_command(app).main(args=[], prog_name="gss decide",
                                         standalone_mode=True)
    except SystemExit as done:
        code = done.code
        return code if isinstance(code, int) else 1
    return 0  # pragma: no cover - standalone mode always exits
