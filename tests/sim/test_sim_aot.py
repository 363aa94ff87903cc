"""The simulator compiled ahead of time: the same matches as Numba's JIT, without Numba.

:mod:`gsscli.sim.jit` chooses, once per process, between the extension module that
``numba.pycc`` builds (the default) and Numba's just-in-time compiler
(``GSSCLI_NATIVE=jit``, or a failed build).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import warnings
from pathlib import Path

import pytest

from gsscli.errors import ConfigError
from gsscli.model import native
from gsscli.sim import jit

ROOT = Path(__file__).resolve().parents[2]


def _run(args: list[str], **env: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, *args], capture_output=True, text=True, cwd=ROOT,
                          env={**os.environ, **env}, check=False, timeout=600)


def test_this_process_runs_the_extension_and_python_cannot_call_an_internal_function() -> None:
    if os.environ.get("GSSCLI_NATIVE") == "jit":  # pragma: no cover - the suite run under the JIT
        pytest.skip("the whole suite runs just in time")
    from gsscli.sim import behaviour, stepper

    assert jit.EXTENSION is not None
    assert stepper._step is jit.EXTENSION.stepper_step  # exported: the extension's
    with pytest.raises(RuntimeError, match=r"behaviour\._intercept is compiled into"):
        behaviour._intercept()  # internal: only inside the exported functions
    assert behaviour._intercept.py_func.__name__ == "_intercept"  # type: ignore[attr-defined]


def test_a_match_imports_neither_numba_nor_llvmlite() -> None:
    code = ("import sys; from gsscli.sim.bench import warm_up; warm_up(); "
            "print(sorted(m for m in ('numba', 'llvmlite', 'scipy') if m in sys.modules))")
    done = _run(["-c", code], GSSCLI_NATIVE="auto")
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["[]"]


def _match(mode: str, tmp: Path, config: str, seed: int) -> tuple[dict[str, object], list[str]]:
    log = tmp / f"{mode}.jsonl"
    done = _run(["-m", "gsscli", "match", config, "--seed", str(seed), "--json", "--log",
                 str(log), "--decisions"], GSSCLI_NATIVE=mode)
    assert done.returncode == 0, done.stderr
    result = json.loads(done.stdout)
    result.pop("timing", None)
    return result, log.read_text().splitlines()


@pytest.mark.slow
@pytest.mark.parametrize(("config", "seed"), [("configs/match.yaml", 5),
                                              ("configs/match-realistic.yaml", 2)])
def test_ahead_of_time_and_just_in_time_play_the_same_match(tmp_path: Path, config: str,
                                                            seed: int) -> None:
    aot, aot_log = _match("aot", tmp_path, config, seed)
    jitted, jit_log = _match("jit", tmp_path, config, seed)
    assert aot == jitted
    assert len(aot_log) > 100 and aot_log == jit_log  # every event, every decision map


def test_the_mode_comes_from_the_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[str] = []

    def fake(name: str, cpu: str, builder: str, what: str, env: dict[str, str]) -> str:
        calls.append(name)
        return "extension"

    monkeypatch.setattr(native, "load_or_build", fake)
    monkeypatch.delenv(jit.BUILDING, raising=False)
    monkeypatch.delenv("NUMBA_DISABLE_JIT", raising=False)
    monkeypatch.setenv("GSSCLI_NATIVE", "auto")
    assert jit._load() == "extension" and calls[0].startswith("gss_sim_")
    for name, value in (("GSSCLI_NATIVE", "jit"), (jit.BUILDING, "1"), ("NUMBA_DISABLE_JIT", "1")):
        with monkeypatch.context() as m:
            m.setenv(name, value)
            assert jit._load() is None  # compiled by Numba: no extension looked for
    assert len(calls) == 1
    monkeypatch.setenv("GSSCLI_NATIVE", "fast")
    with pytest.raises(ConfigError, match="auto, aot or jit"):
        jit._load()


def test_a_failed_build_falls_back_to_the_jit_with_a_warning_or_fails_in_aot_mode(
        monkeypatch: pytest.MonkeyPatch) -> None:
    def failing(*args: object, **kwargs: object) -> None:
        raise RuntimeError("no C compiler")

    monkeypatch.setattr(native, "load_or_build", failing)
    monkeypatch.delenv(jit.BUILDING, raising=False)
    monkeypatch.delenv("NUMBA_DISABLE_JIT", raising=False)
    monkeypatch.setenv("GSSCLI_NATIVE", "auto")
    with pytest.warns(RuntimeWarning,
                      match="the simulator could not be built ahead of time.*no C compiler"):
        assert jit._load() is None
    monkeypatch.setenv("GSSCLI_NATIVE", "aot")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(RuntimeError, match="no C compiler"):
            jit._load()


@pytest.mark.slow
def test_a_failed_build_in_a_fresh_process_still_plays_the_match(tmp_path: Path) -> None:
    # A cache folder that cannot be written: the build fails, the JIT plays the match.
    blocked = tmp_path / "file"
    blocked.write_text("not a folder")
    code = ("import sys, warnings; warnings.simplefilter('always'); "
            "from gsscli.sim import jit; from gsscli.sim.bench import warm_up; warm_up(); "
            "print(jit.EXTENSION is None, 'numba' in sys.modules)")
    done = _run(["-c", code], GSSCLI_NATIVE="auto", GSSCLI_CACHE_DIR=str(blocked / "native"))
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["True", "True"]
    assert "the simulator could not be built ahead of time" in done.stderr
    refused = _run(["-c", code], GSSCLI_NATIVE="aot", GSSCLI_CACHE_DIR=str(blocked / "native"))
    assert refused.returncode != 0 and "Error" in refused.stderr
