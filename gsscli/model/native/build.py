"""Compile the kernel modules: ahead of time with ``numba.pycc`` or just in time.

``python -m gsscli.model.native.build NAME PATH [CPU]`` writes the extension module
``NAME``, built for ``CPU`` (an LLVM CPU name such as ``x86-64-v2``; empty or absent:
the platform's generic baseline), to ``PATH`` (what :func:`gsscli.model.native.kernels`
runs, in a child process, the first time after an install). Numba is imported here
and only here.
"""

from __future__ import annotations

import importlib
import os
import shutil
import sys
import tempfile
from collections.abc import Iterable
from pathlib import Path
from types import ModuleType, SimpleNamespace
from typing import Any

from gsscli.model.native.sources import KERNEL_MODULES

__all__ = ["build_extension", "compile_extension", "jit_kernels"]

# Intel's SVML (when installed) would replace the C library's atan2, acos, … in the
# loops LLVM vectorises, and with it the bits: off, before Numba is first imported.
os.environ.setdefault("NUMBA_DISABLE_INTEL_SVML", "1")


def _kernel_modules() -> list[ModuleType]:
    return [importlib.import_module(f"gsscli.model.native.{m}") for m in KERNEL_MODULES]


def build_extension(name: str, path: Path, cpu: str = "") -> None:
    """Compile every kernel's ``EXPORTS`` into one extension module ``name`` at ``path``.

    Code for ``cpu``, a named level whose features LLVM implies (``x86-64-v2``; never
    ``host``, which would be the CPU *model* with every feature it implies, not those
    the machine exposes), or the platform's generic baseline (``""``); no fast-math: the
    same IEEE arithmetic as numpy, and numpy's error model.
    """
    exports = [(export, signature, getattr(module, export)) for module in _kernel_modules()
               for export, signature in module.EXPORTS.items()]
    compile_extension(name, path, cpu, exports, numpy_errors=True)


def compile_extension(name: str, path: Path, cpu: str,
                      exports: Iterable[tuple[str, str, Any]], numpy_errors: bool) -> None:
    """Compile ``exports`` (name, Numba signature, function) with ``numba.pycc``.

    Built in a temporary folder and moved into place, so that a reader never sees a
    half-written file. ``numpy_errors``: x / 0 is ±inf or NaN (the decision kernels);
    otherwise Python's error model, ZeroDivisionError (the simulator, as its JIT build).
    """
    from numba.pycc import CC, compiler

    if numpy_errors:
        _numpy_error_model(compiler)
    with tempfile.TemporaryDirectory(dir=path.parent) as tmp:
        cc = CC(name)
        cc.output_dir = tmp
        cc.verbose = False
        cc.target_cpu = cpu
        for export, signature, function in exports:
            cc.export(export, signature)(function)
        cc.compile()
        built = next(Path(tmp).glob(f"{name}*"))
        shutil.move(str(built), str(path))


def _numpy_error_model(compiler: ModuleType) -> None:
    """Compile pycc's entry points with numpy's error model, as the JIT fallback does.

    (x / 0 gives ±inf or NaN, as in numpy, instead of raising ZeroDivisionError;
    ``numba.pycc`` has no option for it.)
    """
    compile_extra = compiler.compile_extra
    if getattr(compile_extra, "numpy_error_model", False):
        return

    def with_numpy_errors(*args: object, **kwargs: object) -> object:
        args[5].error_model = "numpy"  # type: ignore[attr-defined]  # the Flags argument
        return compile_extra(*args, **kwargs)

    with_numpy_errors.numpy_error_model = True  # type: ignore[attr-defined]
    compiler.compile_extra = with_numpy_errors  # type: ignore[attr-defined]


def jit_kernels() -> SimpleNamespace:
    """Return the same kernels compiled by Numba's JIT (with its on-disk cache), by export name.

    Compiled for the argument types of each first call rather than for the ``EXPORTS``
    signatures, so that read-only arrays (a strategy's view of the world) are accepted
    as the ahead-of-time module accepts them.
    """
    import numba

    out = {}
    for module in _kernel_modules():
        for export in module.EXPORTS:
            jit = numba.njit(cache=True, error_model="numpy")
            out[export] = jit(getattr(module, export))
    return SimpleNamespace(**out)


if __name__ == "__main__":  # pragma: no cover - run by gsscli.model.native in a child
    build_extension(sys.argv[1], Path(sys.argv[2]), sys.argv[3] if len(sys.argv) > 3 else "")
