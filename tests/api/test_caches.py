"""`gss cache`: which builds are this install's, and `clean` removes only the others'.

A fake cache of each kind in a temporary folder (``$GSSCLI_CACHE_DIR``,
``$NUMBA_CACHE_DIR``): this version's kernels for both CPU levels, older versions',
another Python's, an orphan lock, interrupted and running builds, simulator folders of
this and other versions, and files gsscli never wrote, which must survive everything.
"""

from __future__ import annotations

import importlib.machinery
import json
import os
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from gsscli.api import caches
from gsscli.cli import app
from gsscli.model import native
from gsscli.sim import jitcache

runner = CliRunner()
ABI = importlib.machinery.EXTENSION_SUFFIXES[0]
OLD = "gss_kernels_0123456789abcdef"


def _write(path: Path, size: int) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(b"x" * size)
    return path


@pytest.fixture
def fake(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> dict[str, Path]:
    kdir, sdir = tmp_path / "native", tmp_path / "numba"
    monkeypatch.setenv("GSSCLI_CACHE_DIR", str(kdir))
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(sdir))
    v2, generic = native.module_name(native.X86_64_V2), native.module_name("")
    v3 = native.module_name(native.X86_64_V3)
    paths = {
        "v3": _write(kdir / (v3 + ABI), 1100),
        "v2": _write(kdir / (v2 + ABI), 1000),
        "v2_lock": _write(kdir / (v2 + ABI[:-3] + ".lock"), 0),
        "generic": _write(kdir / (generic + ABI), 900),
        "old": _write(kdir / (OLD + ABI), 800),
        "old_lock": _write(kdir / (OLD + ABI[:-3] + ".lock"), 0),
        "old_v2": _write(kdir / (OLD + "_x86_64_v2" + ABI), 700),
        "py312": _write(kdir / "gss_kernels_fedcba9876543210.cpython-399-fake-abi.so", 600),
        "orphan_lock": _write(kdir / "gss_kernels_00000000000000ff.cpython-311-x.lock", 0),
        "stale_tmp": _write(kdir / "tmpabc" / "gss_kernels_x.so", 50),
        "young_tmp": _write(kdir / "tmpxyz" / "gss_kernels_y.so", 40),
        "not_ours": _write(kdir / "notes.txt", 10),
        "sim_ext": _write(kdir / (jitcache.extension_name(native.X86_64_V3) + ABI), 500),
        "sim_ext_old": _write(kdir / ("gss_sim_00112233445566bb_x86_64_v3" + ABI), 400),
        "sim_now": _write(sdir / jitcache.source_hash() / "f.nbc", 300),
        "sim_old": _write(sdir / "00112233445566aa" / "g.nbc", 200),
        "sim_not_ours": _write(sdir / "some_project" / "h.nbc", 20),
    }
    old = time.time() - 2 * caches.BUILD_GRACE_S
    os.utime(kdir / "tmpabc", (old, old))
    return paths


def _by_name() -> dict[str, caches.CacheEntry]:
    return {e.name: e for e in caches.entries()}


def test_this_installs_builds_are_current_and_the_rest_are_not(fake: dict[str, Path]) -> None:
    got = _by_name()
    v2, generic = native.module_name(native.X86_64_V2), native.module_name("")
    v3 = native.module_name(native.X86_64_V3)
    current = {n for n, e in got.items() if e.current}
    sim_v3 = jitcache.extension_name(native.X86_64_V3)
    assert current == {v3, v2, generic, "tmpxyz", jitcache.source_hash(), sim_v3}
    assert set(got) == current | {OLD, OLD + "_x86_64_v2", "gss_kernels_fedcba9876543210",
                                  "gss_kernels_00000000000000ff", "tmpabc", "00112233445566aa",
                                  "gss_sim_00112233445566bb_x86_64_v3"}
    assert got[sim_v3].note.startswith("simulator, x86-64-v3") and got[sim_v3].size == 500
    assert got["gss_sim_00112233445566bb_x86_64_v3"].note == "other version"
    assert set(got[v2].paths) == {fake["v2"], fake["v2_lock"]} and got[v2].size == 1000
    assert set(got[OLD].paths) == {fake["old"], fake["old_lock"]} and got[OLD].size == 800
    assert got["gss_kernels_fedcba9876543210"].note == "other Python"
    assert got["gss_kernels_00000000000000ff"].note == "lock only"
    assert got["tmpabc"].note == "interrupted build" and got["tmpabc"].size == 50
    in_use = native.module_name(native.cpu_level())
    assert got[in_use].note.endswith(", in use")
    assert got[jitcache.source_hash()].cache == caches.SIMULATOR
    assert got[jitcache.source_hash()].note == "this version's, just in time"


def test_clean_removes_only_other_versions_builds(fake: dict[str, Path]) -> None:
    gone = caches.clean(dry_run=True)
    assert all(p.exists() for p in fake.values())  # a dry run touches nothing
    removable = 800 + 700 + 600 + 50 + 200 + 400
    assert sum(e.size for e in caches.clean()) == sum(e.size for e in gone) == removable
    survivors = {k for k, p in fake.items() if p.exists()}
    assert survivors == {"v3", "v2", "v2_lock", "generic", "young_tmp", "not_ours", "sim_now",
                         "sim_not_ours", "sim_ext"}
    assert caches.clean() == []


def test_clean_everything_spares_what_gsscli_did_not_write(fake: dict[str, Path]) -> None:
    caches.clean(everything=True)
    assert {k for k, p in fake.items() if p.exists()} == {"not_ours", "sim_not_ours"}


def test_missing_cache_folders_are_empty_not_errors(tmp_path: Path,
                                                     monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("GSSCLI_CACHE_DIR", str(tmp_path / "none"))
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path / "nothing"))
    assert caches.entries() == [] and caches.clean(everything=True) == []
    res = runner.invoke(app, ["cache", "show"])
    assert res.exit_code == 0 and "no compiled builds yet" in res.stdout


def test_cli_show_and_clean(fake: dict[str, Path]) -> None:
    shown = json.loads(runner.invoke(app, ["cache", "show", "--json"]).stdout)
    assert shown["removable_bytes"] == 800 + 700 + 600 + 50 + 200 + 400
    assert shown["bytes"] == sum(e["bytes"] for e in shown["entries"])
    assert shown["folders"]["simulator"] == str(fake["sim_now"].parent.parent)
    text = runner.invoke(app, ["cache", "show"])
    assert text.exit_code == 0 and "would remove 7" in text.stdout
    dry = runner.invoke(app, ["cache", "clean", "--dry-run"])
    assert dry.exit_code == 0 and "would remove 7 builds" in dry.stdout and fake["old"].exists()
    done = json.loads(runner.invoke(app, ["cache", "clean", "--json"]).stdout)
    assert done["dry_run"] is False and len(done["removed"]) == 7 and not fake["old"].exists()
    assert "nothing to remove" in runner.invoke(app, ["cache", "clean"]).stdout


def test_a_bad_cpu_level_is_a_user_error(fake: dict[str, Path],
                                         monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("GSSCLI_NATIVE_CPU", "bogus")
    res = runner.invoke(app, ["cache", "show"])
    assert res.exit_code == 2 and "GSSCLI_NATIVE_CPU must be one of" in res.stderr
