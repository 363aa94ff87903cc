"""The compiled kernels' loader (gsscli.model.native): one build, the same bits either way.

The kernels are compiled ahead of time into an extension module (loaded without
Numba) or, as a fallback, by Numba's JIT; both compile the same functions and must
give the same bits. A kernel edit must give a new module name (a fresh build), a
failed build must fall back to the JIT in ``auto`` mode and fail in ``aot`` mode.
"""

from __future__ import annotations

import functools
import importlib.machinery
import math
import os
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from gsscli.errors import ConfigError
from gsscli.model import native
from gsscli.model.native.build import jit_kernels
from gsscli.model.native.layout import N_CONSTS, ROWS


@pytest.fixture()
def fresh_loader() -> Iterator[None]:
    native.kernels.cache_clear()
    yield
    native.kernels.cache_clear()


def _situations(rng: np.random.Generator, n: int = 40) -> Iterator[tuple[np.ndarray, ...]]:
    for _ in range(n):
        own = np.column_stack([rng.uniform(-3.2, 3.2, (4, 2)), rng.uniform(-4, 4, 4)])
        opp = np.column_stack([rng.uniform(-3.2, 3.2, (3, 2)), rng.uniform(-4, 4, 3)])
        ball = rng.uniform([-3.2, -2.2], [3.2, 2.2], (300, 2))
        ball[:5] = own[:5, :2] if len(own) >= 5 else own[:, :2].repeat(2, 0)[:5]  # on robots
        ball[5] = (2.7, 0.0)  # a goal centre
        c = np.array([0.3, 1.2, 0.5, 3.0, 2.7, 0.4, 4.0, 3.5, 0.2, 0.25,
                      rng.choice([0.0, 0.9]), 0.9])
        assert len(c) == N_CONSTS
        yield ball, own, opp, c


def _run(k: object, ball: np.ndarray, own: np.ndarray, opp: np.ndarray,
         c: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    res = np.zeros((ROWS, 2, len(ball)))
    catcher = np.zeros((2, len(ball)), dtype=np.int64)
    k.score_rows(ball[:, 0], ball[:, 1], own, opp, c, res, catcher,  # type: ignore[attr-defined]
                 np.zeros(len(ball), dtype=np.int8))
    return res, catcher


def test_ahead_of_time_and_just_in_time_give_the_same_bits() -> None:
    aot, jit = native.kernels(), jit_kernels()
    assert aot.__file__.endswith(importlib.machinery.EXTENSION_SUFFIXES[0])
    rng = np.random.default_rng(12)
    for ball, own, opp, c in _situations(rng):
        (ra, ca), (rj, cj) = _run(aot, ball, own, opp, c), _run(jit, ball, own, opp, c)
        assert np.array_equal(ra.view(np.int64), rj.view(np.int64))
        assert np.array_equal(ca, cj)
        t_a, h_a = np.empty((4, 300)), np.empty((4, 300))
        t_j, h_j = np.empty((4, 300)), np.empty((4, 300))
        aot.reach_rows(ball[:, 0], ball[:, 1], own, 0.3, 1.2, t_a, h_a)
        jit.reach_rows(ball[:, 0], ball[:, 1], own, 0.3, 1.2, t_j, h_j)
        assert np.array_equal(t_a.view(np.int64), t_j.view(np.int64))
        assert np.array_equal(h_a.view(np.int64), h_j.view(np.int64))


def test_the_kernels_do_not_import_numba_in_the_process() -> None:
    code = ("import sys; from gsscli.model.native import kernels; kernels(); "
            "print('numba' in sys.modules, 'llvmlite' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


def test_an_edit_of_a_kernel_source_gives_a_new_module(tmp_path: Path,
                                                      monkeypatch: pytest.MonkeyPatch) -> None:
    here = Path(native.__file__).parent
    copy = tmp_path / "native"
    shutil.copytree(here, copy, ignore=shutil.ignore_patterns("__pycache__"))
    monkeypatch.setattr(native, "_HERE", copy)
    before = native.module_name()
    assert before == native.module_name()
    for name in (*native.KERNEL_MODULES, "layout", "build", "pairwise", "dribble_cones"):
        src = copy / f"{name}.py"
        text = src.read_text()
        src.write_text(text + "\n# edited\n")
        assert native.module_name() != before, name
        src.write_text(text)
    assert native.module_name() == before


_V2 = frozenset({"fpu", "sse", "sse2", "pni", "ssse3", "sse4_1", "sse4_2", "popcnt", "cx16",
                 "lahf_lm"})
_V3 = _V2 | {"avx", "avx2", "bmi1", "bmi2", "f16c", "fma", "abm", "movbe", "xsave"}


@pytest.mark.parametrize(("machine", "flags", "want"), [
    ("x86_64", _V3, "x86-64-v3"),
    ("x86_64", _V3 - {"fma"}, "x86-64-v2"),  # a VM that masks one of v3's: v2
    ("x86_64", _V3 - {"avx"}, "x86-64-v2"),
    ("x86_64", _V2 | {"avx2"}, "x86-64-v2"),
    ("AMD64", _V2, "x86-64-v2"),
    ("x86_64", _V3 - {"sse4_1"}, ""),  # a VM that masks SSE4.1: the generic build
    ("x86_64", _V2 - {"popcnt"}, ""),
    ("x86_64", None, ""),  # no /proc/cpuinfo (macOS, Windows): generic
    ("aarch64", _V3, ""),
    ("arm64", frozenset(), ""),
])
def test_the_cpu_level_is_the_highest_whose_every_flag_the_machine_lists(
        machine: str, flags: frozenset[str] | None, want: str,
        monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("GSSCLI_NATIVE_CPU", raising=False)
    monkeypatch.setattr(native, "_cpu_flags", lambda: flags)
    assert native.cpu_level(machine) == want
    monkeypatch.setenv("GSSCLI_NATIVE_CPU", "generic")
    assert native.cpu_level(machine) == ""
    for level in ("x86-64-v2", "x86-64-v3"):
        monkeypatch.setenv("GSSCLI_NATIVE_CPU", level)
        if level <= (want or "x86-64-v0"):  # the machine's level or one below it
            assert native.cpu_level(machine) == level
        else:  # asked for, not there: an error now rather than an illegal instruction later
            with pytest.raises(ConfigError, match="does not list the CPU flags"):
                native.cpu_level(machine)


def test_a_bad_cpu_level_is_refused(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("GSSCLI_NATIVE_CPU", "host")
    with pytest.raises(ConfigError, match="auto, generic, x86-64-v2, x86-64-v3"):
        native.cpu_level()


def test_the_cpu_flags_are_read_from_the_first_processor(tmp_path: Path) -> None:
    info = tmp_path / "cpuinfo"
    info.write_text("processor\t: 0\nmodel name\t: Some CPU\nflags\t\t: fpu sse4_1 popcnt\n\n"
                    "processor\t: 1\nflags\t\t: fpu\n")
    assert native._cpu_flags(info) == {"fpu", "sse4_1", "popcnt"}
    info.write_text("processor\t: 0\nFeatures\t: fp asimd\n")  # aarch64 names them so
    assert native._cpu_flags(info) is None
    assert native._cpu_flags(tmp_path / "missing") is None


def test_each_cpu_level_has_its_own_module_name() -> None:
    generic, v2 = native.module_name(), native.module_name("x86-64-v2")
    v3 = native.module_name("x86-64-v3")
    assert v2 == generic + "_x86_64_v2"  # one build per level in a shared cache folder
    assert v3 == generic + "_x86_64_v3"
    suffix = importlib.machinery.EXTENSION_SUFFIXES[0]
    assert native.level_of(f"/cache/{v3}{suffix}") == "x86-64-v3"
    assert native.level_of(f"/cache/{v2}{suffix}") == "x86-64-v2"
    assert native.level_of(f"/cache/{generic}{suffix}") == ""


def test_a_bad_mode_is_refused(monkeypatch: pytest.MonkeyPatch, fresh_loader: None) -> None:
    monkeypatch.setenv("GSSCLI_NATIVE", "fast")
    with pytest.raises(ConfigError, match="auto, aot or jit"):
        native.kernels()


def _failing_build(name: str, path: Path, *args: object, **kwargs: object) -> None:
    raise RuntimeError("no C compiler")


def test_a_failed_build_falls_back_to_the_jit_with_a_warning(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, fresh_loader: None) -> None:
    monkeypatch.setenv("GSSCLI_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(native, "_build", _failing_build)
    with pytest.warns(RuntimeWarning, match="no C compiler"):
        k = native.kernels()
    assert not hasattr(k, "__file__")  # the JIT namespace, not an extension
    rng = np.random.default_rng(3)
    ball, own, opp, c = next(_situations(rng, 1))
    res, _ = _run(k, ball, own, opp, c)
    ref, _ = _run(jit_kernels(), ball, own, opp, c)
    assert np.array_equal(res.view(np.int64), ref.view(np.int64))


def test_aot_mode_fails_loudly_when_the_build_fails(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch, fresh_loader: None) -> None:
    monkeypatch.setenv("GSSCLI_CACHE_DIR", str(tmp_path))
    monkeypatch.setenv("GSSCLI_NATIVE", "aot")
    monkeypatch.setattr(native, "_build", _failing_build)
    with pytest.raises(RuntimeError, match="no C compiler"):
        native.kernels()


@pytest.mark.slow
def test_concurrent_first_uses_build_once_and_both_load(tmp_path: Path) -> None:
    # Two processes need a module not built yet: one builds it under the lock, the
    # other waits and loads the same file. A one-function module (tests/model/
    # tiny_builder.py) built by the kernels' own pycc path, in seconds; the kernels'
    # full build in a fresh cache is test_every_cpu_level_gives_the_same_bits's.
    code = ("from gsscli.model.native import cpu_level, load_or_build; import sys; "
            "m = load_or_build('gss_lock_test', cpu_level(), 'tests.model.tiny_builder', "
            "'the test module'); print(m.__file__); print('numba' in sys.modules); "
            "print(m.twice(1.25))")
    root = Path(__file__).resolve().parents[2]
    env = {**os.environ, "GSSCLI_CACHE_DIR": str(tmp_path)}
    procs = [subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True, env=env, cwd=root)
             for _ in range(2)]
    done = [p.communicate(timeout=600) for p in procs]
    outs = [out.split() for out, _ in done]
    assert all(p.returncode == 0 for p in procs), done
    assert outs[0] == outs[1] and outs[0][1:] == ["False", "2.5"]
    # One of them built (and said so on stderr); the other waited for it.
    assert sum("compiling the test module" in err for _, err in done) == 1
    built = [p for p in tmp_path.iterdir() if p.suffix != ".lock"]
    assert len(built) == 1 and str(built[0]) == outs[0][0]


_MAPS = """
import hashlib, sys
from pathlib import Path
import numpy as np
from gsscli import api
from gsscli.model import native
from gsscli.strategies import MCPriorityParams, MCPriorityStrategy, WorldView
digest = hashlib.sha256()
for path in sorted(Path("configs/situations").glob("*.yaml")):
    sit = api.load_situation(path)
    m = api.decide(sit)
    for name in ("code", "replaced", "ideal", "filtered", "score", "kick", "dribble_time",
                 "axis", "spot", "rotation", "feasible"):
        digest.update(np.ascontiguousarray(getattr(m, name)).tobytes())
    view = WorldView(ball=np.asarray(sit.ball, float), own=np.asarray(sit.own, float),
                     opponents=np.asarray(sit.opponents, float), holder=sit.holder)
    act = MCPriorityStrategy(sit.team, MCPriorityParams()).decide(view, np.random.default_rng(1))
    digest.update(repr(act).encode())
print(native.kernels().__file__, digest.hexdigest())
"""


def _instructions(path: str) -> str | None:
    """The disassembly of a built module (None without objdump)."""
    try:
        return subprocess.run(["objdump", "-d", "--no-show-raw-insn", path], capture_output=True,
                              text=True, check=True, timeout=120).stdout
    except (OSError, subprocess.SubprocessError):
        return None


@pytest.mark.slow
def test_every_cpu_level_gives_the_same_bits(tmp_path: Path) -> None:
    # Every shipped decision map (scorer, kick choice, filter, rules) and mc-priority's
    # choice must be the same bits from a build for each level this machine has: the
    # generic one, x86-64-v2, and the suite's own (this machine's level).
    level = native.cpu_level()
    if level == "":
        pytest.skip("this machine lists no x86-64 level's flags: one build only")
    root = Path(__file__).resolve().parents[2]
    env = {k: v for k, v in os.environ.items() if k != "GSSCLI_NATIVE_CPU"}
    env["GSSCLI_NATIVE"] = "aot"
    below = [lv for lv in native.BUILD_LEVELS if lv != level and lv <= (level or "~")]
    runs = {lv: {**env, "GSSCLI_CACHE_DIR": str(tmp_path), "GSSCLI_NATIVE_CPU": lv or "generic"}
            for lv in below}
    runs[level] = env  # the suite's own cache: this level's build is there, or built once
    procs = {lv: subprocess.Popen([sys.executable, "-c", _MAPS], stdout=subprocess.PIPE,
                                  stderr=subprocess.PIPE, text=True, env=run_env, cwd=root)
             for lv, run_env in runs.items()}  # side by side: each builds its level
    outs = {}
    for lv, proc in procs.items():
        stdout, stderr = proc.communicate(timeout=600)
        assert proc.returncode == 0, stderr
        outs[lv] = stdout.split()
    assert {native.level_of(path) for path, _ in outs.values()} == set(runs)
    assert len({digest for _, digest in outs.values()}) == 1, outs
    # And the builds really are different code: generic x86-64 calls floor; v2 rounds
    # with SSE4.1's roundsd; v3's scorer works on 4 doubles at a time (ymm registers).
    code = {lv: _instructions(path) for lv, (path, _) in outs.items()}
    if code[level] is None:
        pytest.skip("no objdump to look at the instructions")
    assert "roundsd" not in code[""] and "floor" in code[""]
    if native.X86_64_V2 in code:
        assert "roundsd" in code[native.X86_64_V2] and "ymm" not in code[native.X86_64_V2]
    if native.X86_64_V3 in code:
        assert "ymm" in code[native.X86_64_V3]


def test_the_gaussian_filter_sums_in_one_documented_order() -> None:
    # A plain Python loop in the documented order (A = K_r·π by increasing radius, then
    # A·K_θ^T by increasing heading) must give the kernel's very bits: no BLAS, whose
    # order depends on the CPU.
    # Row 0 all kick 0 and row 1 mostly kick 2: the kernel's sums four at a time and
    # those left over.
    rng = np.random.default_rng(5)
    n_r, n_t = 5, 13
    ideal = rng.uniform(-1, 1, (n_r, n_t))
    kick = rng.integers(-1, 3, (n_r, n_t))
    kick[0] = 0
    kick[1, :10] = 2
    kick[kick == 1] = -1  # kicks 0 and 2 taken, kick 1 of the table by no point
    sigma_r, kt = np.array([0.3, 0.5, 0.7]), rng.uniform(0, 1, (3, n_t, n_t))
    kr = np.empty((3, n_r, n_r))  # every kick's K_r
    for k in range(3):
        native.kernels().radial_rows(2.0, sigma_r[k], kr[k])
    out = ideal.copy()
    native.kernels().gaussian_rows(ideal, kick, np.arange(3), kr, kt, out)
    want = ideal.copy()
    for k in (0, 2):
        a = [[0.0] * n_t for _ in range(n_r)]
        for i in range(n_r):
            for j in range(n_r):
                for s in range(n_t):
                    a[i][s] += kr[k, i, j] * ideal[j, s]
        for i in range(n_r):
            for t in range(n_t):
                if kick[i, t] == k:
                    acc = 0.0
                    for s in range(n_t):
                        acc += a[i][s] * kt[k, t, s]
                    want[i, t] = acc
    assert np.array_equal(out.view(np.int64), want.view(np.int64))
    assert np.array_equal(out[kick == -1], ideal[kick == -1])  # no kick: π kept
    np.testing.assert_allclose(out[kick == 0], (kr[0] @ ideal @ kt[0].T)[kick == 0], rtol=1e-12)


def test_the_filter_kernels_sum_their_rows_in_order_and_wrap_the_headings() -> None:
    k = np.empty((6, 6))
    native.kernels().angular_rows(0.8, k)
    h = 2.0 * np.pi * np.arange(6) / 6
    d = h[:, None] - h[None, :]
    d = d + np.floor((np.pi - d) * (1.0 / (2.0 * np.pi))) * (2.0 * np.pi)  # wrap
    raw = [[math.exp(-0.5 * ((d[t, s] / 0.8) * (d[t, s] / 0.8))) for s in range(6)]
           for t in range(6)]
    want = np.array([[v / sum(row) for v in row] for row in raw])  # sum(): left to right
    assert np.array_equal(k.view(np.int64), want.view(np.int64))
    assert np.allclose(k, k.T) and np.allclose(k[1], np.roll(k[0], 1))  # circulant


def test_libm_is_the_c_library_bit_for_bit_with_numpy_broadcasting() -> None:
    from gsscli.model import libm

    rng = np.random.default_rng(8)
    x = np.concatenate([rng.uniform(-20, 20, 3000), [0.0, -0.0, np.pi, -np.pi, np.inf, np.nan]])
    y = rng.uniform(-5, 5, x.shape)
    for ours, ref in ((libm.cos, math.cos), (libm.sin, math.sin)):
        got = ours(x)
        want = np.array([ref(v) if math.isfinite(v) else math.nan for v in x.tolist()])
        assert np.array_equal(got, want, equal_nan=True)
    s = x / 20.0
    want = np.array([math.asin(v) if -1 <= v <= 1 else math.nan for v in s.tolist()])
    assert np.array_equal(libm.arcsin(s), want, equal_nan=True)
    want = np.array([math.atan2(b, a) for a, b in zip(x.tolist(), y.tolist(), strict=True)])
    assert np.array_equal(libm.arctan2(y, x), want, equal_nan=True)
    grid = libm.arctan2(y[:6, None], x[None, :4])  # broadcast like numpy, shape kept
    assert grid.shape == (6, 4) and grid[2, 3] == math.atan2(y[2], x[3])
    out = np.empty((2, 5))
    view = out[:, ::2]  # not contiguous: written all the same
    assert libm.cos(np.ones((2, 3)), out=view) is view and np.all(out[:, ::2] == math.cos(1.0))


def test_both_builds_accept_read_only_inputs() -> None:
    # A strategy's view of the world may be read-only; neither build may refuse it.
    rng = np.random.default_rng(4)
    ball, own, opp, c = next(_situations(rng, 1))
    for a in (ball, own, opp, c):
        a.setflags(write=False)
    (ra, _), (rj, _) = _run(native.kernels(), ball, own, opp, c), _run(jit_kernels(), ball,
                                                                         own, opp, c)
    assert np.array_equal(ra.view(np.int64), rj.view(np.int64))


# ------------------------------------------------------------- the own arc tangent


@functools.cache
def _atan2_loop() -> Any:
    import numba

    from gsscli.model.native.scalar import _atan2

    @numba.njit(error_model="numpy")  # as the kernels are compiled: 0 / 0 is NaN
    def apply(y: np.ndarray, x: np.ndarray, out: np.ndarray) -> None:
        for i in range(x.size):
            out[i] = _atan2(y[i], x[i])

    return apply


def _own_atan2_over(y: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The scorer's ``_atan2`` of each pair, by Numba's JIT (a scalar call each)."""
    out = np.empty_like(x)
    _atan2_loop()(y, x, out)
    return out


@pytest.mark.parametrize("scale", [1e-300, 1e-3, 1.0, 7.0, 1e8])
def test_the_own_atan2_is_within_3_ulp_of_the_c_library(scale: float) -> None:
    rng = np.random.default_rng(int(math.log10(scale)) + 400)
    y, x = rng.uniform(-scale, scale, (2, 200_000))
    x[:1000] = y[:1000] * rng.choice([-1.0, 1.0], 1000)  # the diagonals |x| = |y|
    x[1000:2000] = y[1000:2000] * 0.41421356237309503  # where the reduction starts
    got = _own_atan2_over(y, x)
    want = np.array([math.atan2(a, b) for a, b in zip(y.tolist(), x.tolist(), strict=True)])
    ulp = np.abs(got - want) / np.spacing(np.abs(want))
    assert ulp.max() <= 3.0
    assert np.all(np.abs(got) <= math.pi)
    assert (got == want).mean() > 0.6  # mostly the very same value


def test_the_own_atan2_has_the_c_librarys_special_values() -> None:
    special = [0.0, -0.0, 1.0, -1.0, 1e-310, -1e-310, 3.5, -2.25, math.nan]
    y, x = np.array([(a, b) for a in special for b in special]).T.copy()
    got = _own_atan2_over(y, x)
    want = np.array([math.atan2(a, b) for a, b in zip(y.tolist(), x.tolist(), strict=True)])
    np.testing.assert_array_equal(np.isnan(got), np.isnan(want))
    ok = ~np.isnan(want)
    ulp = np.abs(got[ok] - want[ok]) / np.spacing(np.abs(want[ok]))
    assert ulp.max() <= 3.0
    zeros = want == 0.0  # ±0 and ±π exactly, signs too
    np.testing.assert_array_equal(np.copysign(1.0, got[zeros]), np.copysign(1.0, want[zeros]))
    exact = (x == 0.0) | (y == 0.0)
    np.testing.assert_array_equal(got[exact], want[exact])


def test_the_built_arc_tangent_vectorised_gives_the_scalar_bits() -> None:
    # The suite's build runs own_atan2_rows over contiguous arrays: LLVM vectorises it
    # (2 or 4 lanes); Numba's JIT of a scalar call gives the reference. Equal bits.
    rng = np.random.default_rng(11)
    y, x = rng.normal(size=(2, 100_003))
    y[:7] = [0.0, -0.0, 0.0, -0.0, math.nan, 1.0, -1.0]
    x[:7] = [0.0, 0.0, -0.0, -0.0, 1.0, math.nan, -1.0]
    out = np.empty_like(x)
    native.kernels().own_atan2_rows(y, x, out)
    want = _own_atan2_over(y, x)
    np.testing.assert_array_equal(out, want)
    np.testing.assert_array_equal(np.copysign(1.0, out), np.copysign(1.0, want))


def test_kicks_of_equal_sigma_r_share_their_radial_rows_with_the_same_bits() -> None:
    from gsscli.model.filters import _radial_kernels

    radial, kr = _radial_kernels(6, 2.5, (0.3, 0.15, 0.3, 0.15, 0.7))
    assert radial.tolist() == [0, 1, 0, 1, 2] and kr.shape == (3, 6, 6)
    rng = np.random.default_rng(8)
    n_r, n_t = 6, 11
    kt = rng.uniform(0, 1, (5, n_t, n_t))
    separate = np.empty((5, n_r, n_r))  # one K_r per kick, as before they were shared
    for k, sigma in enumerate((0.3, 0.15, 0.3, 0.15, 0.7)):
        native.kernels().radial_rows(2.5, sigma, separate[k])
    for _ in range(20):
        ideal = rng.uniform(-1, 1, (n_r, n_t))
        kick = rng.integers(-1, 5, (n_r, n_t))
        shared, alone = ideal.copy(), ideal.copy()
        native.kernels().gaussian_rows(ideal, kick, radial, kr, kt, shared)
        native.kernels().gaussian_rows(ideal, kick, np.arange(5), separate, kt, alone)
        assert np.array_equal(shared.view(np.int64), alone.view(np.int64))
        assert not np.array_equal(shared, ideal)  # the filter did filter
