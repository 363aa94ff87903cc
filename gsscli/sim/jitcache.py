"""Where the simulator's Numba cache lives, without importing Numba.

:mod:`gsscli.sim.jit` points Numba's on-disk cache at :func:`cache_dir`: a folder
of ``$NUMBA_CACHE_DIR`` (default ``~/.cache/gsscli/numba``) named by a hash of the
compiled modules' sources (:data:`COMPILED_SOURCES`), so that any edit of them gets
a fresh cache (Numba itself checks only the time stamp of the file a cached function
is defined in, not of the files of the functions it calls). ``gss cache`` reads the
same path here to tell this install's folder from those of other versions.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

__all__ = ["COMPILED_SOURCES", "cache_base", "cache_dir"]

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
