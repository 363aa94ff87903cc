"""Tournaments on a Dask LocalCluster (``--executor dask``): the same results as a local
run, a worker killed mid-run losing and duplicating nothing, plug-in strategies shipped
to workers (or refused, naming the reason), Ctrl-C and --resume, match timeouts.

Skipped when ``distributed`` is not installed (``pip install -e '.[dask]'``; CI does)."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

pytest.importorskip("distributed")

from distributed import Client, LocalCluster

from gsscli.cli import app
from gsscli.errors import ConfigError
from gsscli.tournament import (
    dask_engine,
    load_tournament_config,
    run_tournament,
)
from gsscli.tournament.config import Executor, config_hash
from gsscli.tournament.dask_engine import DaskEngine
from tests.tournament.slow_plugin import SLOW

CONFIG = """\
name: tiny
teams:
  - {{name: GSS, strategy: gss}}
  - {{name: B, strategy: "{other}"}}
pairings:
  - teams: [GSS, B]
matches: {matches}
seed: 4
match: {{half_length_s: {half}, halves: 2}}
{extra}"""

PLUGIN = '''
import time
from gsscli.strategies.greedy import GreedyStrategy

class Plug(GreedyStrategy):
    """Greedy, loaded from this file."""

class Hang(GreedyStrategy):
    def decide(self, view, rng, *, record=False):
        time.sleep(10**6)
'''

runner = CliRunner()


def config(tmp: Path, matches: int = 6, half: int = 20, other: str = "greedy",
           extra: str = "", name: str = "t.yaml") -> Path:
    path = tmp / name
    path.write_text(CONFIG.format(matches=matches, half=half, other=other, extra=extra),
                    encoding="utf-8")
    return path


def lines(folder: Path) -> list[dict[str, Any]]:
    """results.jsonl without the timing part, in file order."""
    out = []
    for line in (folder / "results.jsonl").read_text(encoding="utf-8").splitlines():
        rec = json.loads(line)
        rec.pop("timing")
        out.append(rec)
    return out


def dask(cfg: Any, address: str | None = None) -> Any:
    return cfg.model_copy(update={"executor": Executor(kind="dask", address=address)})


@pytest.fixture(scope="module")
def cluster() -> Any:
    """Two single-threaded worker processes, shared by the tests of this module."""
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=":0", scheduler_kwargs={"dashboard": False}) as lc:
        yield lc


@pytest.fixture(scope="module")
def reference(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """An 8-match tournament played locally in this process: (config, folder)."""
    tmp = tmp_path_factory.mktemp("ref")
    cfg_path = config(tmp, matches=8)
    outcome = run_tournament(load_tournament_config(cfg_path), tmp / "out", workers=1)
    assert outcome.status == "complete" and outcome.played == 8
    return cfg_path, tmp / "out"


@pytest.fixture(scope="module")
def slow_reference(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, Path]:
    """The same against `slow.py:Slow`, whose matches last long enough on any host for
    a worker to be busy when the first result is in (a 40 s match alone is ~15 ms)."""
    tmp = tmp_path_factory.mktemp("slowref")
    (tmp / "slow.py").write_text(SLOW, encoding="utf-8")
    cfg_path = config(tmp, matches=8, other="slow.py:Slow")
    outcome = run_tournament(load_tournament_config(cfg_path), tmp / "out", workers=1)
    assert outcome.status == "complete" and outcome.played == 8
    return cfg_path, tmp / "out"


class Count:
    """An observer counting what the client wrote, and calling ``hook`` on the first."""

    def __init__(self, hook: Any = None) -> None:
        self.written: Counter[tuple[int, int]] = Counter()
        self.hook = hook

    def start(self, *args: object) -> None:
        pass

    def match_done(self, record: dict[str, Any]) -> None:
        self.written[(record["pairing"], record["match"])] += 1
        if self.hook is not None and sum(self.written.values()) == 1:
            self.hook()

    def stop(self) -> None:
        pass


def test_dask_results_are_bit_identical_to_a_local_run(
        reference: tuple[Path, Path], cluster: Any, tmp_path: Path) -> None:
    cfg_path, ref = reference
    cfg = load_tournament_config(cfg_path)
    count = Count()
    outcome = run_tournament(dask(cfg, cluster.scheduler_address), tmp_path / "d",
                             observer=count)
    assert outcome.status == "complete" and outcome.played == 8 and outcome.workers == 2
    assert lines(tmp_path / "d") == lines(ref)
    assert (tmp_path / "d" / "summary.json").read_bytes() == (ref / "summary.json").read_bytes()
    assert set(count.written.values()) == {1}
    run = json.loads((tmp_path / "d" / "manifest.json").read_text())["runs"][-1]
    assert run["executor"].startswith(f"dask ({cluster.scheduler_address}")
    # The workers played: records name their processes, not this one.
    pids = {json.loads(x)["timing"]["worker"]
            for x in (tmp_path / "d" / "results.jsonl").read_text().splitlines()}
    assert os.getpid() not in pids


def test_a_worker_killed_mid_run_has_its_match_replayed_once(
        slow_reference: tuple[Path, Path], cluster: Any, tmp_path: Path) -> None:
    cfg_path, ref = slow_reference
    cfg = load_tournament_config(cfg_path)
    engine = DaskEngine(address=cluster.scheduler_address, match_timeout_s=60)
    killed: list[tuple[int, list[str]]] = []

    def kill_a_busy_worker() -> None:  # the first result is in: others are being played
        deadline = time.monotonic() + 30
        while time.monotonic() < deadline:
            busy = {w: keys for w, keys in engine.client.processing().items() if keys}
            if busy:
                worker, keys = sorted(busy.items())[0]
                pid = engine.client.run(os.getpid, workers=[worker])[worker]
                os.kill(pid, signal.SIGKILL)
                killed.append((pid, list(keys)))
                return
            time.sleep(0.01)

    count = Count(kill_a_busy_worker)
    outcome = run_tournament(cfg, tmp_path / "d", engine=engine, observer=count)
    assert killed, "no worker was busy to be killed"
    assert outcome.status == "complete", outcome.errors
    expected = {(r["pairing"], r["match"]) for r in lines(ref)}
    assert dict(count.written) == dict.fromkeys(expected, 1)  # each written once
    assert lines(tmp_path / "d") == lines(ref)
    pid, keys = killed[0]
    replayed = [json.loads(x) for x in (tmp_path / "d" / "results.jsonl").read_text()
                .splitlines()]
    lost = [r for r in replayed if any(k.startswith(f"gss-match-p{r['pairing']}-m{r['match']}-")
                                       for k in keys)]
    assert lost and all(r["timing"]["worker"] != pid for r in lost)


def test_a_plugin_file_is_shipped_to_workers(cluster: Any, tmp_path: Path,
                                             monkeypatch: pytest.MonkeyPatch) -> None:
    (tmp_path / "plugin.py").write_text(PLUGIN, encoding="utf-8")
    cfg_path = config(tmp_path, matches=2, other="plugin.py:Plug")
    local = run_tournament(load_tournament_config(cfg_path), tmp_path / "local", workers=1)
    assert local.status == "complete"
    cfg = load_tournament_config(cfg_path)
    real = dask_engine.plugin_teams

    def then_hide(cfg: Any) -> Any:
        """The client has read the file; from now on no worker can (another host's)."""
        shipped = real(cfg)
        (tmp_path / "plugin.py").rename(tmp_path / "elsewhere.py")
        return shipped

    monkeypatch.setattr(dask_engine, "plugin_teams", then_hide)
    outcome = run_tournament(dask(cfg, cluster.scheduler_address), tmp_path / "d")
    assert outcome.status == "complete", outcome.errors
    assert lines(tmp_path / "d") == lines(tmp_path / "local")


def test_a_plugin_the_workers_cannot_load_is_refused_naming_why(
        cluster: Any, tmp_path: Path) -> None:
    (tmp_path / "helper_for_plug.py").write_text("from gsscli.strategies.greedy import "
                                                 "GreedyStrategy as Base\n", encoding="utf-8")
    (tmp_path / "plugin.py").write_text("from helper_for_plug import Base\n\n"
                                        "class Plug(Base):\n    pass\n", encoding="utf-8")
    cfg = load_tournament_config(config(tmp_path, matches=2, other="plugin.py:Plug"))
    shutil.rmtree(tmp_path / "__pycache__", ignore_errors=True)
    (tmp_path / "helper_for_plug.py").unlink()  # imported here, nowhere for the workers
    with pytest.raises(ConfigError) as err:
        run_tournament(dask(cfg, cluster.scheduler_address), tmp_path / "d")
    text = str(err.value)
    assert "the Dask workers cannot play this tournament" in text
    assert "team B" in text and "helper_for_plug" in text and "tcp://" in text


def test_a_hanging_match_times_out_on_a_worker_and_the_run_goes_on(
        cluster: Any, tmp_path: Path) -> None:
    (tmp_path / "plugin.py").write_text(PLUGIN, encoding="utf-8")
    cfg = load_tournament_config(config(tmp_path, matches=2, other="plugin.py:Hang",
                                        extra="match_timeout_s: 1.5\n"))
    with Client(cluster.scheduler_address) as client:
        before = set(client.run(os.getpid).values())
        outcome = run_tournament(dask(cfg, cluster.scheduler_address), tmp_path / "d")
        assert outcome.status == "errors"
        assert len(outcome.errors) == 2
        assert all("still running after 1.5 s" in e for e in outcome.errors), outcome.errors
        # The workers left with a stuck thread are restarted (new processes).
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            client.wait_for_workers(2, timeout=60)
            now = set(client.run(os.getpid).values())
            if len(now) == 2 and not now & before:
                break
            time.sleep(0.2)
        assert not now & before, (before, now)


def test_executor_block_is_validated_and_not_part_of_the_config_hash(tmp_path: Path) -> None:
    bad = config(tmp_path, extra="executor: {kind: local, address: 'tcp://h:1'}\n")
    result = runner.invoke(app, ["tournament", str(bad), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2 and "needs `kind: dask`" in result.output
    spaced = config(tmp_path, extra="executor: {kind: dask, address: 'tcp://a b'}\n",
                    name="s.yaml")
    result = runner.invoke(app, ["tournament", str(spaced), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2 and "executor.address" in result.output
    result = runner.invoke(app, ["tournament", str(config(tmp_path)), "--executor", "local",
                                 "--scheduler", "tcp://h:1"])
    assert result.exit_code == 2 and "needs --executor dask" in result.output
    plain = load_tournament_config(config(tmp_path))
    ok = load_tournament_config(config(tmp_path, name="d.yaml",
                                       extra="executor: {kind: dask, address: "
                                             "'tcp://10.0.0.5:8786'}\n"))
    assert ok.executor.address == "tcp://10.0.0.5:8786"
    assert config_hash(ok) == config_hash(plain)


@pytest.mark.slow
def test_cli_dask_ctrl_c_exits_130_and_resume_completes(tmp_path: Path) -> None:
    """A LocalCluster started and closed by the command; Ctrl-C to the whole group.
    Against `slow.py:Slow` (≥ 0.15 s a match), so that 16 matches cannot all be over
    before the interrupt lands."""
    (tmp_path / "slow.py").write_text(SLOW, encoding="utf-8")
    cfg_path = config(tmp_path, matches=16, half=30, other="slow.py:Slow")
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "gsscli", "tournament", str(cfg_path), "--out", str(out),
         "--workers", "2", "--executor", "dask", "--json"], cwd=tmp_path,
        stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        results = out / "results.jsonl"
        while time.monotonic() < deadline and proc.poll() is None:
            if results.exists() and results.read_bytes().count(b"\n") >= 2:
                break
            time.sleep(0.02)
        assert proc.poll() is None, proc.stderr.read() if proc.stderr else ""
        os.killpg(proc.pid, signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=90)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    assert proc.returncode == 130, stderr
    summary = json.loads(stdout)
    assert summary["status"] == "interrupted" and 2 <= summary["matches_done"] < 16
    assert "Traceback" not in stderr
    result = runner.invoke(app, ["tournament", str(cfg_path), "--out", str(out), "--resume",
                                 "--executor", "dask", "--workers", "2", "--json"])
    assert result.exit_code == 0, result.output
    full = run_tournament(load_tournament_config(cfg_path), tmp_path / "ref", workers=1)
    assert full.status == "complete"
    assert lines(out) == lines(tmp_path / "ref")


def _log_on_worker(level: int) -> None:
    import logging

    logging.getLogger("distributed.worker").log(level, "gsscli-test: a worker's %s log",
                                                logging.getLevelName(level))


@pytest.mark.slow
def test_a_local_clusters_worker_logs_below_critical_stay_off_the_terminal(
        capfd: pytest.CaptureFixture[str]) -> None:
    # Dask's shut-down race (a heartbeat meeting the closed scheduler, dask/distributed#7105)
    # logs a traceback at ERROR in a worker; on Ctrl-C it reached stderr.
    import logging

    engine = DaskEngine(workers=1, match_timeout_s=60)
    try:
        engine.client.run(_log_on_worker, logging.ERROR)
        engine.client.run(_log_on_worker, logging.CRITICAL)
        time.sleep(0.5)  # the worker process writes its stderr on its own
    finally:
        engine.close()
    err = capfd.readouterr().err
    assert "a worker's ERROR log" not in err
    assert "a worker's CRITICAL log" in err  # the worker's stderr does reach ours
