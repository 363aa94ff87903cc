"""The decision core's compiled kernels: built once per install, loaded without Numba.

The scorer's inner pass (eqs. 6–16, eq. 8) and the kick choice (eqs. 19–20) are
written once, as scalar Python functions in the ``*_kernel.py`` modules of this
package, and compiled to machine code by Numba. So that ``gss decide`` — a process
that makes one decision and exits — need not import Numba (about twice the cost of
importing numpy), they are compiled **ahead of time** with ``numba.pycc`` into one
ordinary extension module, the first time they are needed after an install (about
half a minute, in a child process, once); every later process loads that file in
a few milliseconds and never imports Numba.

The extension lives in ``$GSSCLI_CACHE_DIR`` (default ``~/.cache/gsscli/native``),
named by a hash of the kernel sources and the Python version, so that an edit of a
kernel (or another Python) builds a fresh one; concurrent first uses (a tournament's
workers, parallel tests) wait on a lock for one build.

``GSSCLI_NATIVE`` selects how the kernels are compiled: ``auto`` (the default: ahead
of time, and Numba's just-in-time compiler with its on-disk cache if that build
fails, e.g. without a C compiler — with one warning), ``aot`` (ahead of time or an
error) or ``jit`` (always just in time; imports Numba in the process). The same
functions, compiled either way, give the same bits (tests/model/test_native.py). The
simulator's step is built the same way, by the same loader (:func:`load_or_build`),
into an extension of its own (:mod:`gsscli.sim.jit`), and follows the same setting.

**Which CPU the ahead-of-time build is for** (:func:`cpu_level`): the highest of the
x86-64 levels this machine says it has — read from ``/proc/cpuinfo``'s flags, on Linux
— of x86-64-v3 (AVX, AVX2, FMA, BMI1/2, F16C, LZCNT, MOVBE, XSAVE on top of v2:
Intel's CPUs since Haswell, 2013, AMD's since Excavator, 2015), x86-64-v2 (SSE3,
SSSE3, SSE4.1/4.2, POPCNT, CMPXCHG16B, LAHF/SAHF: Intel's since Nehalem, 2008, AMD's
since Bulldozer, 2011), else the generic baseline of the platform. The level is in the
extension's name, so a cache folder that machines share (a network home, a container
image) holds one build per level and no machine loads code its CPU lacks. x86-64-v2
gains SSE4.1's ``roundsd``: the generic build calls the C library's ``floor`` for
every angle wrapped (eqs. 8, 11, 12, 20), v2 has it as one instruction; x86-64-v3
gains 4-wide vectors for the scorer's vectorised arc tangents (eqs. 8, 11, 12). Every
level gives the same bits: only IEEE operations and exact ones (floor, sqrt), no
fused multiply-add (nothing is compiled with fast-math) — tested by building each
level. ``GSSCLI_NATIVE_CPU=generic`` forces the baseline build; ``x86-64-v2`` or
``x86-64-v3`` asks for that level, refused on a machine that does not say it has it.
"""

from __future__ import annotations

import hashlib
import importlib.machinery
import importlib.util
import os
import subprocess
import sys
import warnings
from collections.abc import Callable
from functools import lru_cache
from pathlib import Path
from types import ModuleType
from typing import Any

from gsscli.errors import ConfigError
from gsscli.model.native.sources import KERNEL_MODULES

__all__ = ["KERNEL_MODULES", "ahead_of_time", "cache_dir", "cpu_level", "kernels", "level_of",
           "level_suffix", "load_or_build", "module_name", "native_mode"]

_HERE = Path(__file__).parent

#: The CPU flags (as Linux's /proc/cpuinfo names them) of the x86-64-v2 level.
X86_64_V2_FLAGS = frozenset({"cx16", "lahf_lm", "popcnt", "pni", "sse4_1", "sse4_2", "ssse3"})
#: And of x86-64-v3: v2's and AVX, AVX2, BMI1, BMI2, F16C, FMA, LZCNT (``abm``), MOVBE, XSAVE.
X86_64_V3_FLAGS = X86_64_V2_FLAGS | frozenset({"avx", "avx2", "bmi1", "bmi2", "f16c", "fma",
                                               "abm", "movbe", "xsave"})
X86_64_V2 = "x86-64-v2"
X86_64_V3 = "x86-64-v3"
#: Each named level and its flags, the highest first.
_NAMED = ((X86_64_V3, X86_64_V3_FLAGS), (X86_64_V2, X86_64_V2_FLAGS))
#: The levels a build can be for: the named ones, then ``""`` (generic).
BUILD_LEVELS = (*(level for level, _ in _NAMED), "")
#: What ``$GSSCLI_NATIVE_CPU`` accepts.
_LEVELS = ("auto", "generic", *sorted(level for level, _ in _NAMED))


def _cpu_flags(cpuinfo: Path = Path("/proc/cpuinfo")) -> frozenset[str] | None:
    """Return the first processor's flags in ``cpuinfo`` (Linux), None if unreadable."""
    try:
        with open(cpuinfo, encoding="ascii", errors="replace") as f:
            for line in f:
                key, sep, value = line.partition(":")
                if sep and key.strip() == "flags":
                    return frozenset(value.split())
    except OSError:
        return None
    return None


def cpu_level(machine: str | None = None) -> str:
    """Return the CPU the ahead-of-time build targets: ``"x86-64-v3"``, ``"x86-64-v2"`` or ``""``.

    ``""`` is the generic baseline. ``machine`` (default ``os.uname().machine``) is for
    tests; the flags are this machine's (:func:`_cpu_flags`). ``$GSSCLI_NATIVE_CPU``
    (``auto``, ``generic``, ``x86-64-v2``, ``x86-64-v3``) overrides the choice; asking
    for a level on a machine that does not list its flags is an error
    (:class:`~gsscli.errors.ConfigError`, like any other bad value), not a crash later.
    """
    want = os.environ.get("GSSCLI_NATIVE_CPU", "auto")
    if want not in _LEVELS:
        raise ConfigError(f"GSSCLI_NATIVE_CPU must be one of {', '.join(_LEVELS)}, not {want!r}")
    if want == "generic":
        return ""
    if machine is None:  # os.uname where there is one: platform's import costs 2 ms
        machine = os.uname().machine if hasattr(os, "uname") else ""
    flags = (_cpu_flags() or frozenset()) if machine.lower() in ("x86_64", "amd64") else frozenset()
    has = [level for level, needs in _NAMED if needs <= flags]
    if want == "auto":
        return has[0] if has else ""
    if want not in has:
        needs = dict(_NAMED)[want]
        raise ConfigError(f"GSSCLI_NATIVE_CPU={want}, but this machine does not list the "
                          f"CPU flags of that level ({', '.join(sorted(needs))})")
    return want


def cache_dir() -> Path:
    """Folder of the built extensions: ``$GSSCLI_CACHE_DIR`` or ``~/.cache/gsscli/native``."""
    base = os.environ.get("GSSCLI_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "gsscli", "native")
    return Path(base)


def module_name(cpu: str = "") -> str:
    """Return the extension's module name: a hash of this package's sources and Python.

    Every ``.py`` file of the package counts (kernels, their helper modules, the
    layout, the builder), so that any edit builds a fresh extension; a build for a
    CPU level (:func:`cpu_level`) has the level in its name.
    """
    digest = hashlib.sha256(sys.version.encode())
    for path in sorted(_HERE.glob("*.py")):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return f"gss_kernels_{digest.hexdigest()[:16]}{level_suffix(cpu)}"


def level_suffix(cpu: str) -> str:
    """Return the module name's ending for a CPU level (``""`` for the generic build)."""
    return "_" + cpu.replace("-", "_") if cpu else ""


def level_of(path: str | Path) -> str:
    """Return the level an extension module was built for, from its file name (``""``: generic)."""
    stem = Path(path).name.split(".")[0]
    return next((level for level, _ in _NAMED if stem.endswith(level_suffix(level))), "")


def _extension_path(name: str) -> Path:
    return cache_dir() / (name + importlib.machinery.EXTENSION_SUFFIXES[0])


def _load_extension(name: str, path: Path) -> ModuleType:
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:  # pragma: no cover - an extension path always has one
        raise ImportError(f"cannot load {path}")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _build(name: str, path: Path, cpu: str = "", builder: str = "gsscli.model.native.build",
           what: str = "the decision kernels", env: dict[str, str] | None = None) -> None:
    """Build an extension for ``cpu`` in a child process (which imports Numba), under a lock.

    The child runs ``python -m BUILDER NAME PATH CPU`` (with ``env`` added to this
    process's environment); ``what`` names the kernels in the message people see.
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_suffix(".lock"), "w") as lock:
        try:
            import fcntl
            fcntl.flock(lock, fcntl.LOCK_EX)
        except ImportError:  # pragma: no cover - Windows: no lock, a build is atomic anyway
            pass
        if path.exists():  # another process built it while this one waited
            return
        sys.stderr.write(f"gsscli: compiling {what} (once after an install or "
                         "an update, about half a minute)...\n")
        sys.stderr.flush()
        done = subprocess.run(
            [sys.executable, "-m", builder, name, str(path), cpu],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, check=False,
            env=None if env is None else {**os.environ, **env})
        if done.returncode != 0 or not path.exists():
            raise RuntimeError(f"building {what} failed:\n{done.stdout[-2000:]}")


def load_or_build(name: str, cpu: str, builder: str, what: str,
                  env: dict[str, str] | None = None) -> ModuleType:
    """Load the extension module ``name`` from :func:`cache_dir`, building it first if missing.

    :func:`kernels` uses it for the decision kernels, :mod:`gsscli.sim.jit` for the
    simulator's (``builder``: the module that builds it, see :func:`_build`).
    """
    path = _extension_path(name)
    if not path.exists():
        _build(name, path, cpu, builder, what, env)
    return _load_extension(name, path)


def native_mode() -> str:
    """Return ``$GSSCLI_NATIVE`` (``auto``, ``aot`` or ``jit``; default ``auto``), checked."""
    mode = os.environ.get("GSSCLI_NATIVE", "auto")
    if mode not in ("auto", "aot", "jit"):
        raise ConfigError(f"GSSCLI_NATIVE must be auto, aot or jit, not {mode!r}")
    return mode


@lru_cache(maxsize=1)
def kernels() -> Any:
    """Return the compiled kernels (a module, or a namespace of jitted functions).

    Their names are those of the kernel modules' ``EXPORTS``.
    """
    built = ahead_of_time(module_name, "gsscli.model.native.build", "the decision kernels")
    if built is not None:
        return built
    from gsscli.model.native.build import jit_kernels

    return jit_kernels()


def ahead_of_time(name: Callable[[str], str], builder: str, what: str,
                  env: dict[str, str] | None = None) -> ModuleType | None:
    """Return the extension ``name(cpu_level())`` as ``$GSSCLI_NATIVE`` asks, else None.

    None means: compile just in time — asked for (``jit``), or the build failed in
    ``auto`` mode (one warning; ``aot`` raises instead). :func:`kernels` and the
    simulator (:mod:`gsscli.sim.jit`) both choose this way; ``builder``, ``what`` and
    ``env`` are :func:`load_or_build`'s.
    """
    mode = native_mode()
    if mode == "jit":
        return None
    cpu = cpu_level()
    try:
        return load_or_build(name(cpu), cpu, builder, what, env=env)
    except (OSError, ImportError, RuntimeError) as exc:
        if mode == "aot":
            raise
        warnings.warn(f"gsscli: {what} could not be built ahead of time ({exc}); compiling "
                      "just in time instead", RuntimeWarning, stacklevel=3)
        return None
