"""The output folder of a tournament: ``manifest.json``, ``results.jsonl``, ``summary.json``.

``manifest.json`` records what made the folder — the config as resolved (kick
tables and other files inlined) and its hash, the plan, the base seed, the
versions of gsscli, Python and numpy — and when: the first start, the last end
and one entry per run (a resumed tournament has several). It is what ``--resume``
compares against and what ``gss report`` reads the plan from.
"""

from __future__ import annotations

import contextlib
import fcntl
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

__all__ = ["MANIFEST", "RESULTS", "SUMMARY", "Folder", "now_iso"]

MANIFEST, RESULTS, SUMMARY = "manifest.json", "results.jsonl", "summary.json"
LOCK = ".lock"
MANIFEST_FORMAT = "gsscli-tournament/1"


def now_iso() -> str:
    """The current UTC time, ISO 8601 to the second."""
    return datetime.now(UTC).isoformat(timespec="seconds")


def versions() -> dict[str, str]:
    """The versions a result may depend on."""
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


class Folder:
    """A tournament's output folder at ``path``."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.manifest_path = self.path / MANIFEST
        self.results_path = self.path / RESULTS
        self.summary_path = self.path / SUMMARY

    @contextlib.contextmanager
    def lock(self) -> Iterator[None]:
        """Hold the folder for one run: a second `gss tournament` on the same folder
        would interleave its lines with ours, so it is refused (ConfigError)."""
        try:
            self.path.mkdir(parents=True, exist_ok=True)
            fd = os.open(self.path / LOCK, os.O_RDWR | os.O_CREAT, 0o644)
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
            os.close(fd)  # closing releases the lock

    def read_manifest(self) -> dict[str, Any] | None:
        """The manifest, None if there is none; LogFormatError (a ConfigError) if it is
        unreadable, beyond :data:`~gsscli.configs.jsonfile.MANIFEST`'s limits or its
        fields are damaged (:func:`~gsscli.tournament.manifest.check_manifest`)."""
        data = read_json(self.manifest_path, MANIFEST_LIMITS, missing_ok=True)
        if data is not None:
            check_manifest(data, str(self.manifest_path), MANIFEST_FORMAT)
        return data

    def plan(self) -> tuple[TournamentPlan, dict[str, Any]]:
        """The plan and manifest of an existing folder (for ``gss report``)."""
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
                workers: int, config_file: str | None) -> dict[str, Any]:
        """Create (or, with ``resume``, check and reopen) the folder; return the manifest
        with a new run entry, already written.

        Raises
        ------
        ConfigError
            The folder holds another tournament, or one made by a different config.
        """
        digest = config_hash(cfg)
        old = self.read_manifest() if self.path.is_dir() else None
        if old is None and self.results_path.exists():
            raise ConfigError(f"{self.path}: holds {RESULTS} but no {MANIFEST}; cannot tell "
                              "which config made it — choose another --out", path=self.path)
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
        self.path.mkdir(parents=True, exist_ok=True)
        run = {"started": now_iso(), "finished": None, "status": "running",
               "workers": workers, "played": 0, "versions": versions()}
        if old is not None:
            manifest = old
            manifest["runs"] = [*manifest.get("runs", []), run]
            manifest.update(status="running", finished=None)
        else:
            manifest = {
                "format": MANIFEST_FORMAT,
                "name": cfg.name,
                "config_file": config_file,
                "config_hash": digest,
                "base_seed": cfg.seed,
                **{f"{k}_version": v for k, v in versions().items() if k != "platform"},
                "platform": versions()["platform"],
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
        write_json(self.summary_path, summary)
