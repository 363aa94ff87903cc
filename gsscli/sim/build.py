"""Compile the simulator's exported functions ahead of time, with ``numba.pycc``.

``python -m gsscli.sim.build NAME PATH [CPU]`` writes the extension module ``NAME``,
built for ``CPU`` (``x86-64-v2``, ``x86-64-v3``; empty or absent: the platform's
generic baseline), to ``PATH``. :mod:`gsscli.sim.jit` runs it in a child process,
with ``GSSCLI_SIM_BUILDING=1`` so that the modules it imports are compiled by Numba,
the first time the simulator is imported after an install. Every function decorated
``@njit(export=SIGNATURE)`` in :data:`gsscli.sim.jitcache.COMPILED_SOURCES` is
exported under :func:`gsscli.sim.jit.export_name`; the functions they call are
compiled into them. Python's error model (``ZeroDivisionError``), as the
just-in-time build's; no fast-math.
"""

from __future__ import annotations

import importlib
import os
import sys
from pathlib import Path

__all__ = ["build_extension"]


def build_extension(name: str, path: Path, cpu: str = "") -> None:
    """Compile every exported simulator function into the extension ``name`` at ``path``."""
    os.environ["GSSCLI_SIM_BUILDING"] = "1"  # before gsscli.sim.jit is first imported
    from gsscli.model.native.build import compile_extension
    from gsscli.sim import jit
    from gsscli.sim.jitcache import COMPILED_SOURCES

    if jit.EXTENSION is not None:  # pragma: no cover - imported earlier in another mode
        raise RuntimeError("gsscli.sim.jit was imported ahead of time; cannot build")
    for source in COMPILED_SOURCES:
        importlib.import_module(f"gsscli.sim.{source.removesuffix('.py')}")
    exports = [(export, signature, function)
               for export, (function, signature) in sorted(jit.EXPORTED.items())]
    compile_extension(name, path, cpu, exports, numpy_errors=False)


if __name__ == "__main__":  # pragma: no cover - run by gsscli.sim.jit in a child
    build_extension(sys.argv[1], Path(sys.argv[2]), sys.argv[3] if len(sys.argv) > 3 else "")
