"""Array views that Numba does not count references to, for the kernels' per-point loops.

Numba counts the references to every array a compiled function binds, the array
parameters of each inlined helper included: an atomic increment when the helper is
entered and a decrement when it is left. Its pruning pass removes the pairs within a
basic block, but not those around a helper's loop, so a kernel that calls helpers
per point pays a pair per array, per point and per helper — a quarter of the kick
choice's time (docs/performance.md, "Eighth round").

:func:`borrowed` gives a view of an array's memory with a null meminfo, for which
``NRT_incref`` and ``NRT_decref`` return at once. A borrowed view must not outlive
the array it views: the kernels borrow their arguments (the caller holds those) and
their scratch arrays, which they then :func:`keep` to their end (Numba frees an array
after its last use, and the views are not uses).

Compiled by :mod:`gsscli.model.native`; only its kernel modules import this module.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar, cast

from numba.core import cgutils, types
from numba.extending import intrinsic

__all__ = ["borrowed", "keep"]


@intrinsic
def _borrowed(typingctx: Any, arr: types.Array) -> Any:
    """Return a view of ``arr`` (the same type) that is not reference-counted."""
    if not isinstance(arr, types.Array):  # pragma: no cover - a typing error at build time
        return None

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        src = context.make_array(arr)(context, builder, value=args[0])
        view = context.make_array(arr)(context, builder)
        for field in ("parent", "nitems", "itemsize", "data", "shape", "strides"):
            setattr(view, field, getattr(src, field))
        view.meminfo = cgutils.get_null_value(view.meminfo.type)
        return view._getvalue()

    return arr(arr), codegen


@intrinsic
def _keep(typingctx: Any, arr: types.Array) -> Any:
    """Use ``arr`` (do nothing with it), so that Numba frees it only after this call."""
    if not isinstance(arr, types.Array):  # pragma: no cover - a typing error at build time
        return None

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        return context.get_dummy_value()

    return types.none(arr), codegen


_A = TypeVar("_A")

# The intrinsics under their public names, typed as what they do in compiled code (a
# Numba intrinsic takes the typing context as its first parameter, which type checkers
# would otherwise ask for).
borrowed = cast("Callable[[_A], _A]", _borrowed)
keep = cast("Callable[[Any], None]", _keep)
