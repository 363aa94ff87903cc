"""Where the simulator's compiled code lives, without importing Numba.

Ahead of time (the default, :mod:`gsscli.sim.jit`): one extension module,
:func:`extension_name`, in the decision kernels' folder
(:func:`gsscli.model.native.cache_dir`), named by a hash of the compiled modules'
sources (:data:`COMPILED_SOURCES`), the builder and Python, and the CPU level.

Just in time (``GSSCLI_NATIVE=jit``): :mod:`gsscli.sim.jit` points Numba's on-disk
cache at :func:`cache_dir`, a folder of ``$NUMBA_CACHE_DIR`` (default
``~/.cache/gsscli/numba``) named by a hash of the same sources, so that any edit of
them gets a fresh cache (Numba itself checks only the time stamp of the file a cached
function is defined in, not of the files of the functions it calls).

``gss cache`` reads both names here to tell this install's builds from those of other
versions.
"""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

from gsscli.model import native

__all__ = ["COMPILED_SOURCES", "cache_base", "cache_dir", "extension_name"]

#: Every module of :mod:`gsscli.sim` that defines a compiled function (a test checks).
COMPILED_SOURCES = ("jit.py", "state.py", "dynamics.py", "ball.py", "behaviour.py",
                    "referee.py", "plan.py", "contest.py", "stepper.py")


def cache_base() -> Path:
    """Return the folder of all versions' caches (``$NUMBA_CACHE_DIR``, or the default)."""
    return Path(os.environ.get("NUMBA_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.expanduser("~/.cache"), "gsscli", "numba"))


def source_hash() -> str:
    """Return the 16 hex digits naming this version's folder: a hash of :data:`COMPILED_SOURCES`."""
    digest = hashlib.sha256()
    here = Path(__file__).parent
    for name in COMPILED_SOURCES:
        digest.update((here / name).read_bytes())
    return digest.hexdigest()[:16]


def cache_dir() -> Path:
    """Return Numba's cache folder for this version of the compiled sources."""
    return cache_base() / source_hash()


#: The ahead-of-time extension's name starts with this.
EXTENSION_PREFIX = "gss_sim_"


def extension_name(cpu: str = "") -> str:
    """Return the simulator's extension module name for the CPU level ``cpu`` (``""``: generic).

    A hash of :data:`COMPILED_SOURCES`, the builder (``build.py``) and the Python
    version, then the level, as the decision kernels' (:func:`gsscli.model.native.module_name`).
    """
    digest = hashlib.sha256(sys.version.encode())
    digest.update(source_hash().encode())
    digest.update((Path(__file__).parent / "build.py").read_bytes())
    return f"{EXTENSION_PREFIX}{digest.hexdigest()[:16]}{native.level_suffix(cpu)}"
