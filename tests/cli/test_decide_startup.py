"""`gss decide`'s start-up (issue 12): what it imports, and that its fast path prints,
fails and exits exactly as before and as the typer application does.

A plain ``gss decide FILE... [--json] [--top N] [--plot PNG]`` runs without typer
(:mod:`gsscli.cli.fast`); every other command line goes to typer. These tests run real
processes — imports and exit codes are process matters — and never time anything.
"""

from __future__ import annotations

import io
import json
import os
import re
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import pytest

from gsscli.cli import fast
from tests.conftest import ROOT, SITUATIONS

SHIPPED = sorted(SITUATIONS.glob("*.yaml"))
#: `gss decide` of each shipped situation (text and --json), byte for byte: the text as
#: printed by the code before the start-up work (revision fe5fd23); the JSON as printed
#: since the Gaussian filter sums in one fixed order (docs/performance.md) — before, its
#: BLAS matrix products gave filtered scores whose last bits depended on the CPU, so that
#: fe5fd23's JSON differed between an AVX-512 and an AVX2 machine (the text did not);
#: three JSON files again since the scorer's arc tangent is its own (issue 12, seventh
#: round): their scores moved by at most 2.2e-16, the text and every choice did not.
BEFORE = Path(__file__).parent / "decide_output"

#: Runs ENTRY ("module:function") as the `gss` console script with the arguments after it.
HARNESS = """
import importlib, sys
entry, sys.argv = sys.argv[1], ["gss", *sys.argv[2:]]
module, _, name = entry.partition(":")
getattr(importlib.import_module(module), name)()
"""
#: The same, with gsscli.api.load_situation raising the exception given first.
RAISING = """
import importlib, sys
import gsscli.api
from gsscli.errors import ConfigError, StrategyCrash
exc, entry, sys.argv = eval(sys.argv[1]), sys.argv[2], ["gss", *sys.argv[3:]]
def load_situation(path):
    raise exc
gsscli.api.load_situation = load_situation
module, _, name = entry.partition(":")
getattr(importlib.import_module(module), name)()
"""
ENTRY = "gsscli.cli:main"  # the console script's (and python -m gsscli's)
TYPER = "gsscli.cli.commands:main"  # the typer application alone


def env(**extra: str) -> dict[str, str]:
    """Return a child's environment: this checkout, buffered output, no size or colour forced."""
    out = {k: v for k, v in os.environ.items()
           if k not in ("COLUMNS", "LINES", "FORCE_COLOR", "NO_COLOR", "TTY_COMPATIBLE",
                        "TTY_INTERACTIVE", "JUPYTER_COLUMNS", "JUPYTER_LINES",
                        "PYTHONUNBUFFERED")
           and not k.endswith("_COMPLETE")}
    out.update({"PYTHONPATH": str(ROOT), "PYTHONIOENCODING": "utf-8", **extra})
    return out


def gss(*args: str | Path, entry: str = ENTRY, raising: str | None = None,
        **extra: str) -> subprocess.CompletedProcess[bytes]:
    prefix = ["-c", HARNESS] if raising is None else ["-c", RAISING, raising]
    return subprocess.run([sys.executable, *prefix, entry, *map(str, args)], cwd=ROOT,
                          env=env(**extra), capture_output=True, timeout=300, check=False)


def outcome(p: subprocess.CompletedProcess[bytes]) -> tuple[int, bytes, bytes]:
    return p.returncode, p.stdout, p.stderr


@pytest.mark.parametrize("as_json", [False, True], ids=["text", "json"])
@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_decide_prints_byte_for_byte_what_it_printed_before(path: Path, as_json: bool) -> None:
    args = ["-m", "gsscli", "decide", str(path.relative_to(ROOT))] + ["--json"] * as_json
    p = subprocess.run([sys.executable, *args], cwd=ROOT, env=env(), capture_output=True,
                       timeout=300, check=False)
    assert (p.returncode, p.stderr) == (0, b"")
    assert p.stdout == (BEFORE / f"{path.stem}.{'json' if as_json else 'txt'}").read_bytes()


#: ``python -m gsscli ARGS``, listing every module in sys.modules at exit on stderr.
MODULES = """
import atexit, json, runpy, sys
atexit.register(lambda: sys.stderr.write("\\nmodules: " + json.dumps(sorted(sys.modules))))
sys.argv = ["gss", *sys.argv[1:]]
runpy.run_module("gsscli", run_name="__main__", alter_sys=True)
"""


def imported(*args: str) -> set[str]:
    """Every module ``python -m gsscli ARGS`` has imported when it exits."""
    p = subprocess.run([sys.executable, "-c", MODULES, *args], cwd=ROOT, env=env(),
                       capture_output=True, text=True, timeout=300, check=False)
    assert p.returncode == 0, p.stderr[-2000:]
    names = set(json.loads(p.stderr.rpartition("\nmodules: ")[2]))
    assert "gsscli.model.decision" in names  # it did decide
    return names


def starting(names: set[str], *packages: str) -> set[str]:
    return {n for n in names if n.split(".")[0] in packages or n.startswith(packages)}


NOT_FOR_DECIDE = ("numba", "llvmlite", "gsscli.sim", "gsscli.tournament", "gsscli.strategies",
                  "scipy", "matplotlib", "pandas", "gsscli.plotting")


@pytest.mark.parametrize("as_json", [False, True], ids=["text", "json"])
def test_plain_decide_imports_no_simulator_no_plotting_and_no_typer(as_json: bool) -> None:
    names = imported("decide", str(SHIPPED[0]), *["--json"] * as_json)
    assert starting(names, *NOT_FOR_DECIDE, "typer", "click") == set()
    if as_json:
        assert starting(names, "rich") == set()  # nothing is drawn
    else:
        assert {"rich.console", "rich.table"} <= names


def test_decide_under_typer_imports_no_simulator_and_no_other_command() -> None:
    names = imported("decide", str(SHIPPED[0]), "--top=3")  # a form left to typer
    assert "typer" in names
    assert starting(names, *NOT_FOR_DECIDE) == set()
    assert starting(names, "gsscli.cli.match", "gsscli.cli.tournament", "gsscli.cli.bench",
                    "gsscli.cli.kicks", "gsscli.cli.replay", "gsscli.cli.power") == set()


@pytest.fixture(scope="module")
def odd(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Situation files that fail: malformed YAML, no holder (absolute kick table path)."""
    d = tmp_path_factory.mktemp("odd")
    text = re.sub(r"^kicks: (\S+)$", lambda m: f"kicks: {(SITUATIONS / m[1]).resolve()}",
                  SHIPPED[0].read_text(encoding="utf-8"), flags=re.M)
    (d / "bad.yaml").write_text("ball: [0, 0\nown: [\n", encoding="utf-8")
    (d / "noholder.yaml").write_text(re.sub(r"^holder:.*$", "", text, flags=re.M),
                                     encoding="utf-8")
    return d


A, B = (str(p.relative_to(ROOT)) for p in SHIPPED[:2])
FAST_FORMS = {
    "text": [A],
    "json": [A, "--json"],
    "two files, top 5": [A, B, "--top", "5"],
    "options first, top 0": ["--json", "--top", "0", A, B],
    "missing file": ["no-such.yaml"],
    "missing file with ANSI codes": ["no\x1b[1msuch.yaml", "--json"],
    "second file missing": [A, "no-such.yaml", "--json"],
    "another kind of config": ["configs/match.yaml"],
    "malformed YAML": ["{odd}/bad.yaml"],
    "no holder": ["{odd}/noholder.yaml", "--json"],
}


@pytest.mark.parametrize("args", FAST_FORMS.values(), ids=FAST_FORMS.keys())
def test_the_fast_path_prints_and_exits_as_typer_does(args: list[str], odd: Path) -> None:
    args = [a.format(odd=odd) for a in args]
    assert fast.parse_decide(args) is not None  # this form does take the fast path
    got = outcome(gss("decide", *args))
    assert got == outcome(gss("decide", *args, entry=TYPER))
    assert got[0] in (0, 2)


def test_an_ascii_terminal_gets_what_typer_gives_it() -> None:
    # typer's echo re-encodes a misconfigured (ASCII) stream; rich cannot print π̂ to it.
    for args in (["nö-such.yaml"], [A]):
        got = outcome(gss("decide", *args, PYTHONIOENCODING="ascii"))
        assert got == outcome(gss("decide", *args, entry=TYPER, PYTHONIOENCODING="ascii"))
    assert got[0] == 3 and b"internal error: UnicodeEncodeError" in got[2]


def test_the_fast_path_draws_the_picture_as_typer_does(tmp_path: Path) -> None:
    fast_png, typer_png = tmp_path / "fast.png", tmp_path / "typer.png"
    got = gss("decide", A, "--json", "--plot", fast_png)
    want = gss("decide", A, "--json", "--plot", typer_png, entry=TYPER)
    assert got.returncode == want.returncode == 0
    assert got.stdout == want.stdout
    assert got.stderr.replace(b"fast.png", b"typer.png") == want.stderr == (
        f"picture: {typer_png}\n".encode())
    assert fast_png.stat().st_size > 1000


RAISED = {  # what the command raises -> the exit code both paths give it
    "ConfigError('x.yaml: bad')": 2,
    "StrategyCrash('a strategy failed')": 3,
    "RuntimeError('a bug')": 3,
    "SystemExit(4)": 3,
    "KeyboardInterrupt()": 130,
    "BrokenPipeError()": 0,
}


@pytest.mark.parametrize(("raised", "code"), RAISED.items(), ids=RAISED.keys())
def test_an_exception_of_the_command_exits_as_under_typer(raised: str, code: int) -> None:
    got = outcome(gss("decide", A, raising=raised))
    assert got == outcome(gss("decide", A, raising=raised, entry=TYPER))
    assert got[0] == code
    assert (got[2] != b"") == (code != 0)


@pytest.mark.parametrize("tokens", [
    [], ["--help"], ["-h"], [A, "--help"], [A, "--top=3"], [A, "--top", "51"],
    [A, "--top", "-1"], [A, "--top", " 3"], [A, "--top", "x"], [A, "--top"], [A, "--plot"],
    [A, "--plot", "--json"], [A, "--plot", ""], [A, "--"], ["--", A], [A, "-"], [A, "-j"],
    [A, "--jso"], [A, "--version"], [""], ["--json"],
], ids=repr)
def test_forms_typer_must_parse_are_left_to_it(tokens: list[str]) -> None:
    assert fast.parse_decide(tokens) is None
    assert fast.run(["decide", *tokens]) is None


def test_plain_forms_are_parsed_as_typer_would_pass_them() -> None:
    assert fast.parse_decide([A, "--top", "07", "--plot", "m.png", B, "--json", "--top", "50"]
                             ) == {"situations": [Path(A), Path(B)], "as_json": True,
                                   "plot": Path("m.png"), "top": 50}
    assert fast.parse_decide([A]) == {"situations": [Path(A)], "as_json": False, "plot": None,
                                      "top": 3}


def test_a_file_typer_would_refuse_to_read_is_left_to_it(monkeypatch: pytest.MonkeyPatch
                                                           ) -> None:
    monkeypatch.setattr(fast.os, "access", lambda path, mode: False)  # as if unreadable
    assert fast.parse_decide([A]) is None
    assert fast.parse_decide(["does-not-exist.yaml"]) is not None  # typer takes it as it is


def test_other_commands_and_completion_are_left_to_typer(monkeypatch: pytest.MonkeyPatch
                                                           ) -> None:
    assert fast.run(["score", A]) is None
    assert fast.run([]) is None
    monkeypatch.setenv("_GSS_COMPLETE", "bash_complete")
    assert fast.run(["decide", A]) is None


@pytest.mark.parametrize("err", [False, True], ids=["stdout", "stderr"])
@pytest.mark.parametrize("encoding", ["utf-8", "ascii", "latin-1"])
@pytest.mark.parametrize("message", ["plain", "", "π̂ = +0.31 — ñ", "a \x1b[1mbold\x1b[0m word"],
                         ids=["plain", "empty", "unicode", "ansi"])
def test_echo_writes_what_typer_echo_writes(message: str, encoding: str, err: bool,
                                            monkeypatch: pytest.MonkeyPatch) -> None:
    import typer

    from gsscli.cli.edge import echo

    def written(how: Callable[..., None]) -> bytes | str:
        raw = io.BytesIO()
        stream = io.TextIOWrapper(raw, encoding=encoding,
                                  errors="backslashreplace" if err else "strict")
        monkeypatch.setattr(sys, "stderr" if err else "stdout", stream)
        try:
            how(message, err=err)
        except UnicodeEncodeError:
            return "UnicodeEncodeError"
        stream.flush()
        return raw.getvalue()

    assert written(echo) == written(typer.echo)


EXITING = """
import atexit, sys, threading, time
from gsscli.cli.fast import exit_now
atexit.register(lambda: print("atexit ran"))
sys.stdout.write("buffered, ")
if sys.argv[1:] == ["thread"]:
    threading.Thread(target=lambda: (time.sleep(0.2), print("thread done"))).start()
exit_now(7)
"""


@pytest.mark.parametrize("thread", [False, True], ids=["alone", "with a thread"])
def test_exit_now_keeps_what_an_exit_must_do(thread: bool) -> None:
    p = subprocess.run([sys.executable, "-c", EXITING, *["thread"] * thread], env=env(),
                       capture_output=True, text=True, timeout=60, check=False)
    assert p.returncode == 7
    if thread:  # joined as at any exit, then the atexit handlers
        assert p.stdout == "buffered, thread done\natexit ran\n"
    else:
        assert p.stdout == "buffered, atexit ran\n"


#: Counts this process's threads when it exits (after `gss` main's own exit handling).
THREADS_AT_EXIT = """
import atexit, os, sys
atexit.register(lambda: print("threads", len(os.listdir("/proc/self/task")),
                               os.environ.get("OPENBLAS_NUM_THREADS")))
""" + HARNESS


def _threads_at_exit(code: str, env: dict[str, str], *args: str) -> tuple[int, str]:
    done = subprocess.run([sys.executable, "-c", code, *args], env=env, cwd=ROOT,
                          capture_output=True, text=True, check=True)
    _, count, value = done.stdout.strip().splitlines()[-1].split()
    return int(count), value


@pytest.mark.skipif(not Path("/proc/self/task").is_dir() or len(os.sched_getaffinity(0)) < 2,
                    reason="counts threads in /proc, needs two CPUs or more")
def test_gss_runs_numpys_blas_on_one_thread_unless_told_otherwise() -> None:
    # Without the variables OpenBLAS reads for its thread count (a Dask test earlier in
    # the same pytest process leaves OMP_NUM_THREADS=1 in os.environ: Dask's nanny sets it).
    env = {k: v for k, v in os.environ.items()
           if k not in ("OPENBLAS_NUM_THREADS", "GOTO_NUM_THREADS", "OMP_NUM_THREADS")}
    plain = ["gsscli.cli:main", "decide", str(SHIPPED[0]), "--json"]
    # gss itself: no BLAS thread (each would spin ~0.1 s on another core at start-up).
    assert _threads_at_exit(THREADS_AT_EXIT, env, *plain) == (1, "1")
    # A user's own setting is kept.
    assert _threads_at_exit(THREADS_AT_EXIT, {**env, "OPENBLAS_NUM_THREADS": "2"},
                            *plain) == (2, "2")
    # Without it, numpy's OpenBLAS starts its threads: what the setting saves.
    count, value = _threads_at_exit(THREADS_AT_EXIT.replace(HARNESS, "import numpy"), env)
    assert count > 1 and value == "None"
