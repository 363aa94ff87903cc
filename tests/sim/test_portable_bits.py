"""Decisions and matches do not depend on the CPU numpy runs on (issue 12).

numpy picks SIMD versions of some functions by the CPU (on AVX-512 its own arctan2,
sin, cos, exp, which differ from the C library's in the last bit; BLAS kernels too).
The decision core calls the C library through compiled kernels instead, so the
shipped situations' decision maps and mc-priority evaluations, and a match, computed
with numpy's dispatch switched off above its baseline and another BLAS kernel, must
have the very same bits. (On an AVX2 machine this checks the AVX2 dispatch and the BLAS;
on an AVX-512 one, SVML too. The code before, aefda91, fails it on an AVX2 machine.)
"""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from tests.conftest import ROOT

PROBE = """
import hashlib, pathlib
import numpy as np
from gsscli import api
from gsscli.sim.config import MatchConfig
from gsscli.sim.log import MemoryLog, dumps
from gsscli.sim.match import play_match
from gsscli.strategies import MCPriorityParams, MCPriorityStrategy, WorldView
h = hashlib.sha256()
for path in sorted(pathlib.Path("configs/situations").glob("*.yaml")):
    sit = api.load_situation(path)
    m = api.decide(sit)
    for a in (m.ideal, m.filtered, m.score, m.dribble_time, m.axis, m.spot):
        h.update(np.ascontiguousarray(a).tobytes())
    view = WorldView(ball=np.asarray(sit.ball, dtype=float), own=np.asarray(sit.own, dtype=float),
                     opponents=np.asarray(sit.opponents, dtype=float), holder=sit.holder)
    ev = MCPriorityStrategy(sit.team, MCPriorityParams()).evaluate(view, np.random.default_rng(1))
    for a in (ev.heading, ev.prob, ev.value, ev.finals):
        h.update(np.ascontiguousarray(a).tobytes())
cfg = MatchConfig.model_validate({
    "name": "portable", "half_length_s": 45.0, "log": {"frame_interval_s": 0.5},
    "teams": [{"name": "A", "strategy": "gss"}, {"name": "B", "strategy": "mc-priority"}]})
log = MemoryLog()
r = play_match(cfg, 3, log=log, record_decisions=True)
h.update("\\n".join(dumps(x) for x in log.records if x["type"] != "header").encode())
print(r.score, h.hexdigest())
"""


def _dispatched() -> list[str]:
    try:
        from numpy._core import _multiarray_umath as umath
    except ImportError:  # pragma: no cover - numpy < 2
        from numpy.core import _multiarray_umath as umath  # type: ignore[no-redef]
    return [f for f in umath.__cpu_dispatch__ if umath.__cpu_features__.get(f)]


def _play(**env: str) -> str:
    out = subprocess.run([sys.executable, "-c", PROBE], cwd=ROOT, capture_output=True,
                         text=True, timeout=600, env={**os.environ, **env}, check=False)
    assert out.returncode == 0, out.stderr[-2000:]
    return out.stdout.strip()


@pytest.mark.slow
def test_decisions_are_the_same_with_numpy_simd_dispatch_and_blas_kernel_changed() -> None:
    features = _dispatched()
    if not features:
        pytest.skip("numpy dispatches nothing above its baseline on this CPU")
    plain = _play()
    # Also another BLAS kernel (OpenBLAS picks one by the CPU; a matrix product with
    # the Sandy Bridge kernel differs from the Haswell one's in the last bits).
    assert plain == _play(NPY_DISABLE_CPU_FEATURES=" ".join(features),
                          OPENBLAS_CORETYPE="Sandybridge")
