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
functions, compiled either way, give the same bits (tests/model/test_native.py).
"""

from __future__ import annotations

import hashlib
import importlib.machinery
import importlib.util
import os
import subprocess
import sys
import warnings
from functools import lru_cache
from pathlib import Path
from types import ModuleType
from typing import Any

from gsscli.model.native.sources import KERNEL_MODULES

__all__ = ["KERNEL_MODULES", "cache_dir", "kernels", "module_name"]

_HERE = Path(__file__).parent


def cache_dir() -> Path:
    """Folder of the built extensions: ``$GSSCLI_CACHE_DIR`` or ``~/.cache/gsscli/native``."""
    base = os.environ.get("GSSCLI_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "gsscli", "native")
    return Path(base)


def module_name() -> str:
    """Return the extension's module name: a hash of this package's sources and Python.

    Every ``.py`` file of the package counts (kernels, their helper modules, the
    layout, the builder), so that any edit builds a fresh extension.
    """
    digest = hashlib.sha256(sys.version.encode())
    for path in sorted(_HERE.glob("*.py")):
        digest.update(path.name.encode())
        digest.update(path.read_bytes())
    return f"gss_kernels_{digest.hexdigest()[:16]}"


def _extension_path(name: str) -> Path:
    return cache_dir() / (name + importlib.machinery.EXTENSION_SUFFIXES[0])


def _load_extension(name: str, path: Path) -> ModuleType:
    spec = importlib.util.spec_from_file_location(name, path)
    if spec is None or spec.loader is None:  # pragma: no cover - an extension path always has one
        raise ImportError(f"cannot load {path}")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _build(name: str, path: Path) -> None:
    """Build the extension in a child process (which imports Numba), under a lock."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with open(path.with_suffix(".lock"), "w") as lock:
        try:
            import fcntl
            fcntl.flock(lock, fcntl.LOCK_EX)
        except ImportError:  # pragma: no cover - Windows: no lock, a build is atomic anyway
            pass
        if path.exists():  # another process built it while this one waited
            return
        sys.stderr.write("gsscli: compiling the decision kernels (once after an install or "
                         "an update, about half a minute)...\n")
        sys.stderr.flush()
        done = subprocess.run(
            [sys.executable, "-m", "gsscli.model.native.build", name, str(path)],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, check=False)
        if done.returncode != 0 or not path.exists():
            raise RuntimeError(f"building the compiled kernels failed:\n{done.stdout[-2000:]}")


@lru_cache(maxsize=1)
def kernels() -> Any:
    """Return the compiled kernels (a module, or a namespace of jitted functions).

    Their names are those of the kernel modules' ``EXPORTS``.
    """
    mode = os.environ.get("GSSCLI_NATIVE", "auto")
    if mode not in ("auto", "aot", "jit"):
        raise ValueError(f"GSSCLI_NATIVE must be auto, aot or jit, not {mode!r}")
    if mode != "jit":
        name = module_name()
        path = _extension_path(name)
        try:
            if not path.exists():
                _build(name, path)
            return _load_extension(name, path)
        except (OSError, ImportError, RuntimeError) as exc:
            if mode == "aot":
                raise
            warnings.warn(f"gsscli: compiled kernels unavailable ahead of time ({exc}); "
                          "compiling them just in time instead", RuntimeWarning, stacklevel=2)
    from gsscli.model.native.build import jit_kernels

    return jit_kernels()
