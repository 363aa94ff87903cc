"""The compiled code gsscli keeps on disk: what is there, what is this install's, clean-up.

Two caches, each written the first time it is needed after an install or an update:

- **compiled kernels**, ahead of time: one extension module per version of the sources,
  Python and CPU level, with its ``.lock``, in ``$GSSCLI_CACHE_DIR`` (default
  ``~/.cache/gsscli/native``): the decision kernels' (:mod:`gsscli.model.native`,
  ``gss_kernels_<hash>[_<level>].<abi>.so``, about 0.8 MB) and the simulator's
  (:mod:`gsscli.sim.jit`, ``gss_sim_<hash>[_<level>].<abi>.so``, about 0.5 MB).
- **simulator**, just in time (``GSSCLI_NATIVE=jit``, or when the build above failed):
  Numba's cache, one folder per version of the simulator's sources, in
  ``$NUMBA_CACHE_DIR`` (default ``~/.cache/gsscli/numba``); 3–10 MB each, more when
  many checkouts of one version share it (Numba keys its files by the source file's path).

Neither is ever cleaned by gsscli on its own — a cache folder may be shared by other
versions (an older checkout, ``gss bench --baseline-ref``) that would otherwise build
again and again — so every update leaves the previous version's builds behind.
:func:`clean` removes them: every entry that is not this install's (``current``), and
with ``everything`` the current ones too (rebuilt on next use: the kernels in 10–40 s,
the simulator in about 25 s on the 2-core test machine). Only names gsscli writes are
touched: ``gss_kernels_*`` and ``gss_sim_*`` files and ``tmp*`` folders of interrupted
builds in the kernels' folder, 16-hex-digit folders in the simulator's.
"""

from __future__ import annotations

import importlib.machinery
import re
import shutil
import time
from dataclasses import dataclass
from pathlib import Path

from gsscli.model import native
from gsscli.sim import jitcache

__all__ = ["CacheEntry", "cache_roots", "clean", "entries"]

KERNELS = "compiled kernels"
SIMULATOR = "simulator"
#: An interrupted build's temporary folder is left alone for this long (a build takes < 1 min).
BUILD_GRACE_S = 3600.0

_KERNEL_FILE = re.compile(
    r"^((?:gss_kernels|gss_sim)_[0-9a-f]{16}(?:_[a-z0-9_]+)?)(\..+)?\.(so|pyd|lock)$")
_SIM_FOLDER = re.compile(r"^[0-9a-f]{16}$")


@dataclass(frozen=True)
class CacheEntry:
    """One build in a cache: a kernels module (with its lock) or a simulator folder.

    Attributes
    ----------
    cache : :data:`KERNELS` or :data:`SIMULATOR`.
    name : the module's name, or the folder's.
    paths : the files or folder that make it up.
    size : bytes on disk.
    current : built from this install's sources (for this Python, for the kernels).
    note : what it is, for people ("x86-64-v2, in use", "other version", …).
    """

    cache: str
    name: str
    paths: tuple[Path, ...]
    size: int
    current: bool
    note: str


def cache_roots() -> dict[str, Path]:
    """Return each cache's folder (after ``$GSSCLI_CACHE_DIR`` and ``$NUMBA_CACHE_DIR``)."""
    return {KERNELS: native.cache_dir(), SIMULATOR: jitcache.cache_base()}


def _size(path: Path) -> int:
    try:
        if path.is_dir() and not path.is_symlink():
            return sum(p.lstat().st_size for p in path.rglob("*") if not p.is_dir())
        return path.lstat().st_size
    except OSError:  # removed while we looked
        return 0


def _kernel_entries(root: Path, now: float) -> list[CacheEntry]:
    level = native.cpu_level()
    abi = importlib.machinery.EXTENSION_SUFFIXES[0]
    mine = {native.module_name(cpu): cpu for cpu in native.BUILD_LEVELS}
    mine.update({jitcache.extension_name(cpu): cpu for cpu in native.BUILD_LEVELS})
    groups: dict[str, list[Path]] = {}
    out = []
    for path in sorted(root.iterdir()) if root.is_dir() else []:
        m = _KERNEL_FILE.match(path.name)
        if m and path.is_file():
            groups.setdefault(m.group(1), []).append(path)
        elif path.is_dir() and path.name.startswith("tmp"):
            old = now - path.stat().st_mtime > BUILD_GRACE_S
            out.append(CacheEntry(KERNELS, path.name, (path,), _size(path), not old,
                                  "interrupted build" if old else "build in progress"))
    for name, paths in groups.items():
        size = sum(_size(p) for p in paths)
        built = [p for p in paths if p.suffix != ".lock"]
        if name in mine and any(p.name == name + abi for p in built):
            cpu = mine[name]
            where = ", in use" if cpu == level else ""
            what = "simulator, " if name.startswith(jitcache.EXTENSION_PREFIX) else ""
            out.append(CacheEntry(KERNELS, name, tuple(paths), size, True,
                                  f"{what}{cpu or 'generic'}{where}"))
        elif name in mine:
            out.append(CacheEntry(KERNELS, name, tuple(paths), size, True, "lock only"))
        else:
            other_abi = built and not any(p.name.endswith(abi) for p in built)
            note = "other Python" if other_abi else "other version"
            out.append(CacheEntry(KERNELS, name, tuple(paths), size, False,
                                  note if built else "lock only"))
    return out


def _simulator_entries(root: Path) -> list[CacheEntry]:
    mine = jitcache.source_hash()
    out = []
    for path in sorted(root.iterdir()) if root.is_dir() else []:
        if path.is_dir() and _SIM_FOLDER.match(path.name):
            current = path.name == mine
            # Used by GSSCLI_NATIVE=jit (or a failed ahead-of-time build) only.
            out.append(CacheEntry(SIMULATOR, path.name, (path,), _size(path), current,
                                  "this version's, just in time" if current
                                  else "other version"))
    return out


def entries() -> list[CacheEntry]:
    """Every build in both caches, the kernels first, each in name order."""
    roots = cache_roots()
    return _kernel_entries(roots[KERNELS], time.time()) + _simulator_entries(roots[SIMULATOR])


def clean(everything: bool = False, dry_run: bool = False) -> list[CacheEntry]:
    """Remove every entry that is not current (all of them with ``everything``).

    Returns the entries removed (or, with ``dry_run``, that would be). A file another
    process has loaded stays usable by it (the system keeps its pages); a process of
    another version that later needs its build makes it again.
    """
    gone = [e for e in entries() if everything or not e.current]
    if not dry_run:
        for e in gone:
            for path in e.paths:
                if path.is_dir() and not path.is_symlink():
                    shutil.rmtree(path, ignore_errors=True)
                else:
                    path.unlink(missing_ok=True)
    return gone
