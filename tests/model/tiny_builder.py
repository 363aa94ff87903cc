"""A one-function extension module, built as the kernels are, for tests of the build lock.

``python -m tests.model.tiny_builder NAME PATH [CPU]`` — what
:func:`gsscli.model.native.load_or_build` runs as its builder: a real ``numba.pycc``
build, through the same :func:`~gsscli.model.native.build.compile_extension`, of a
module small enough to build in seconds instead of the kernels' half minute.
"""

from __future__ import annotations

import sys
from pathlib import Path

from gsscli.model.native.build import compile_extension


def twice(x: float) -> float:
    return 2.0 * x


if __name__ == "__main__":
    compile_extension(sys.argv[1], Path(sys.argv[2]), sys.argv[3] if len(sys.argv) > 3 else "",
                      [("twice", "f8(f8)", twice)], numpy_errors=True)
