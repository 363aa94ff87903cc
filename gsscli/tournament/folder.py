"""The output folder of a tournament: ``manifest.json``, ``results.jsonl``, ``summary.json``.

``manifest.json`` records what made the folder — the config as resolved (kick
tables and other files inlined) and its hash, the plan, the base seed, the
versions of gsscli, Python and numpy, and a hash of the code behind each team's
strategy (``code``: see :func:`code_fingerprint`) — and when: the first start, the
last end and one entry per run (a resumed tournament has several). It is what
``--resume`` compares against (a changed config or changed code is refused) and what
``gss report`` reads the plan from.

A folder without a manifest is used only if it is new or empty: gsscli never
overwrites a ``summary.json`` (or anything else) it did not write.
"""

from __future__ import annotations

import contextlib
import fcntl
import functools
import hashlib
import inspect
import json
import os
import platform
import sys
from collections.abc import Iterator
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np

from gsscli import __version__
from gsscli.configs.jsonfile import MANIFEST as MANIFEST_LIMITS
from gsscli.configs.jsonfile import read_json
from gsscli.errors import ConfigError
from gsscli.tournament.config import TournamentConfig, config_hash
from gsscli.tournament.manifest import check_manifest
from gsscli.tournament.plan import TournamentPlan

__all__ = ["MANIFEST", "RESULTS", "SUMMARY", "Folder", "code_changes", "code_fingerprint",
           "now_iso"]

MANIFEST, RESULTS, SUMMARY = "manifest.json", "results.jsonl", "summary.json"
LOCK = ".lock"
MANIFEST_FORMAT = "gsscli-tournament/1"


def now_iso() -> str:
    """Return the current UTC time, ISO 8601 to the second."""
    return datetime.now(UTC).isoformat(timespec="seconds")


def versions() -> dict[str, str]:
    """Return the versions a result may depend on."""
    import scipy

    return {"gsscli": __version__, "python": platform.python_version(),
            "numpy": np.__version__, "scipy": scipy.__version__,
            "platform": f"{sys.platform}-{platform.machine()}"}


def write_json(path: Path, data: Any) -> None:
    """Write ``data`` as indented JSON, atomically (a crash leaves the old file)."""
    tmp = path.with_name(path.name + ".tmp")
    with tmp.open("w", encoding="utf-8") as fh:
        json.dump(data, fh, indent=2, allow_nan=False)
        fh.write("\n")
        fh.flush()
        os.fsync(fh.fileno())
    os.replace(tmp, path)


def _file_hash(path: Path) -> str:
    try:
        return "sha256:" + hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError as exc:
        return f"unreadable ({exc.strerror or exc})"


@functools.cache
def _gsscli_source_hash() -> str:
    """One hash over every ``.py`` file of the gsscli package (path and content)."""
    root = Path(__file__).resolve().parents[1]
    h = hashlib.sha256()
    for path in sorted(root.rglob("*.py")):
        h.update(str(path.relative_to(root)).encode() + b"\0")
        h.update(path.read_bytes() + b"\0")
    return "sha256:" + h.hexdigest()


def _strategy_files(cls: type) -> list[Path]:
    """Return the source files of ``cls`` and of its bases not gsscli's or Python's.

    These are a plug-in file, or the module(s) of a ``module:Class`` (not what they
    import).
    """
    files: list[Path] = []
    for klass in cls.__mro__:
        top = klass.__module__.split(".")[0]
        if top == "gsscli" or top in sys.stdlib_module_names:
            continue  # gsscli's sources are hashed as one; Python's by its version
        try:
            src = inspect.getsourcefile(klass)
        except TypeError:
            src = None
        if src is not None and (path := Path(src).resolve()) not in files:
            files.append(path)
    return files


def code_fingerprint(cfg: TournamentConfig) -> dict[str, Any]:
    """Return what the results depend on besides the config.

    That is the gsscli sources (simulator and built-in strategies, one hash) and, per
    team with a plug-in strategy, a hash of each source file of its class (the plug-in
    file, or the module of ``module:Class``).
    """
    teams: dict[str, Any] = {}
    for team in cfg.teams:
        cls = team.strategy.strategy_class()
        files = _strategy_files(cls)
        teams[team.name] = {"strategy": team.strategy.name,
                            "files": {str(f): _file_hash(f) for f in files}}
    return {"gsscli_source": _gsscli_source_hash(), "teams": teams}


def code_changes(old: dict[str, Any], cfg: TournamentConfig) -> list[str]:
    """List what differs between the manifest ``old`` and this process.

    Compared are the gsscli, numpy and Python versions and :func:`code_fingerprint`;
    the list is empty when nothing did.
    """
    changes: list[str] = []
    now = versions()
    for key in ("gsscli", "numpy", "python"):
        was = old.get(f"{key}_version")
        if was != now[key]:
            changes.append(f"{key} {was or '(not recorded)'} -> {now[key]}")
    was_code = old.get("code")
    code = code_fingerprint(cfg)
    if not isinstance(was_code, dict):
        return [*changes, "the manifest records no code hashes (made by an older gsscli)"]
    if was_code.get("gsscli_source") != code["gsscli_source"]:
        changes.append("the gsscli sources (simulator, built-in strategies) changed")
    recorded = was_code.get("teams")
    was_teams: dict[str, Any] = recorded if isinstance(recorded, dict) else {}
    for name, info in code["teams"].items():
        changes += _team_changes(name, info, was_teams.get(name))
    return changes


def _team_changes(name: str, info: dict[str, Any], before: Any) -> list[str]:
    """List what differs in team ``name``'s source files from ``before`` (as recorded)."""
    if not isinstance(before, dict):
        return [f"team {name}: no code hash recorded"]
    changes: list[str] = []
    listed = before.get("files")
    old_files: dict[str, Any] = listed if isinstance(listed, dict) else {}
    for path, digest in info["files"].items():
        if path not in old_files:
            changes.append(f"team {name} ({info['strategy']}): {path} is new")
        elif old_files[path] != digest:
            changes.append(f"team {name} ({info['strategy']}): {path} changed")
    for path in old_files:
        if path not in info["files"]:
            changes.append(f"team {name} ({info['strategy']}): {path} is no longer used")
    return changes


# Files of ours that may sit in a folder without a manifest (a first run cut short).
_OURS_WITHOUT_MANIFEST = {LOCK, MANIFEST + ".tmp"}


class Folder:
    """A tournament's output folder at ``path``."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.manifest_path = self.path / MANIFEST
        self.results_path = self.path / RESULTS
        self.summary_path = self.path / SUMMARY

    @contextlib.contextmanager
    def lock(self) -> Iterator[None]:
        """Hold the folder for one run.

        A second `gss tournament` on the same folder would interleave its lines with
        ours, so it is refused (ConfigError).
        """
        lock_path = self.path / LOCK
        try:
            self.path.mkdir(parents=True, exist_ok=True)
            created = not lock_path.exists()
            fd = os.open(lock_path, os.O_RDWR | os.O_CREAT, 0o644)
        except OSError as exc:
            raise ConfigError(f"{self.path}: cannot use this folder ({exc.strerror or exc})",
                              path=self.path) from None
        try:
            try:
                fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            except BlockingIOError:
                other = os.pread(fd, 32, 0).decode(errors="replace").strip() or "?"
                raise ConfigError(f"{self.path}: another gss tournament (pid {other}) is "
                                  "writing to this folder; wait for it or choose another "
                                  "--out", path=self.path) from None
            os.ftruncate(fd, 0)
            os.pwrite(fd, str(os.getpid()).encode(), 0)
            yield
        finally:
            if created and not self.manifest_path.exists():  # refused: leave no trace
                with contextlib.suppress(OSError):
                    lock_path.unlink()
            os.close(fd)  # closing releases the lock

    def read_manifest(self) -> dict[str, Any] | None:
        """Return the manifest, None if there is none.

        Raises LogFormatError (a ConfigError) if it is unreadable, beyond
        :data:`~gsscli.configs.jsonfile.MANIFEST`'s limits or its fields are damaged
        (:func:`~gsscli.tournament.manifest.check_manifest`).
        """
        data = read_json(self.manifest_path, MANIFEST_LIMITS, missing_ok=True)
        if data is not None:
            check_manifest(data, str(self.manifest_path), MANIFEST_FORMAT)
        return data

    def plan(self) -> tuple[TournamentPlan, dict[str, Any]]:
        """Return the plan and manifest of an existing folder (for ``gss report``)."""
        if not self.path.is_dir():
            raise ConfigError(f"{self.path}: no such folder", path=self.path)
        manifest = self.read_manifest()
        if manifest is None:
            raise ConfigError(f"{self.path}: no {MANIFEST} here; is this a tournament's "
                              "output folder (`gss tournament ... --out DIR`)?", path=self.path)
        try:
            return TournamentPlan.from_dict(manifest["plan"]), manifest
        except (KeyError, TypeError, ValueError, IndexError) as exc:
            raise ConfigError(f"{self.manifest_path}: the plan is damaged ({exc})",
                              path=self.manifest_path) from None

    def prepare(self, cfg: TournamentConfig, plan: TournamentPlan, *, resume: bool,
                workers: int | None, config_file: str | None, force: bool = False,
                notes: list[str] | None = None) -> dict[str, Any]:
        """Create (or, with ``resume``, check and reopen) the folder.

        Return the manifest with a new run entry, already written.

        Raises
        ------
        ConfigError
            The folder holds another tournament, one made by a different config or
            different code (unless ``force``), or files gsscli did not write.
        """
        digest = config_hash(cfg)
        old = self.read_manifest() if self.path.is_dir() else None
        if old is None and self.path.is_dir():
            foreign = sorted(p.name for p in self.path.iterdir()
                             if p.name not in _OURS_WITHOUT_MANIFEST)
            if foreign:
                shown = ", ".join(foreign[:5]) + (f" and {len(foreign) - 5} more"
                                                  if len(foreign) > 5 else "")
                raise ConfigError(f"{self.path}: holds files but no {MANIFEST} ({shown}); "
                                  "gsscli did not write them and will not overwrite them "
                                  "— choose a new or empty --out", path=self.path)
        if old is not None and not resume:
            raise ConfigError(f"{self.path}: already holds a tournament "
                              f"({old.get('status', '?')}); pass --resume to play what is "
                              "missing, or choose another --out", path=self.path)
        if old is not None and old.get("config_hash") != digest:
            made_by = old.get("config_file") or "another config"
            raise ConfigError([f"{self.path}: was made by a different config ({made_by}, "
                               f"{old.get('config_hash')}); this one is {digest}",
                               "refusing to resume into it: results would mix; "
                               "choose another --out"], path=self.path)
        changed = code_changes(old, cfg) if old is not None else []
        if changed and not force:
            raise ConfigError([f"{self.path}: the code changed since this tournament "
                               "started: " + "; ".join(changed),
                               "refusing to resume: results of two versions would mix; "
                               "pass --force to resume anyway, or choose another --out"],
                              path=self.path)
        self.path.mkdir(parents=True, exist_ok=True)
        code = code_fingerprint(cfg)
        run: dict[str, Any] = {"started": now_iso(), "finished": None, "status": "running",
               "workers": workers, "played": 0, "versions": versions(), "code": code}
        if changed:
            run["forced"] = changed
            if notes is not None:
                notes.append("--force: resuming although the code changed ("
                             + "; ".join(changed) + ")")
        if old is not None:
            manifest = old
            manifest["runs"] = [*manifest.get("runs", []), run]
            manifest.update(status="running", finished=None)
            if changed:  # the newest code is what a further resume compares against
                manifest.update(code=code, **{f"{k}_version": v for k, v in
                                              versions().items() if k != "platform"})
        else:
            manifest = {
                "format": MANIFEST_FORMAT,
                "name": cfg.name,
                "config_file": config_file,
                "config_hash": digest,
                "base_seed": cfg.seed,
                **{f"{k}_version": v for k, v in versions().items() if k != "platform"},
                "platform": versions()["platform"],
                "code": code,
                "started": run["started"],
                "finished": None,
                "status": "running",
                "runs": [run],
                "plan": plan.to_dict(),
                "config": cfg.model_dump(mode="json"),
            }
        write_json(self.manifest_path, manifest)
        return manifest

    def finish(self, manifest: dict[str, Any], status: str, played: int) -> None:
        """Record the end of the current run."""
        end = now_iso()
        manifest["runs"][-1].update(finished=end, status=status, played=played)
        manifest.update(finished=end, status=status)
        write_json(self.manifest_path, manifest)

    def write_summary(self, summary: dict[str, Any]) -> None:
        """Write ``summary.json`` atomically (:func:`write_json`)."""
        write_json(self.summary_path, summary)
