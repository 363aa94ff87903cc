"""When a tournament's results arrive: poll ``results.jsonl`` while ``gss tournament`` runs.

Usage (docs/performance.md, "Sixteenth session")::

    python scripts/tournament_timeline.py                       # Table 1 on 2 workers
    python scripts/tournament_timeline.py --workers 1
    python scripts/tournament_timeline.py tournaments/ci-regression.yaml --runs 3

Prints, per run, when the output folder appeared, when each result line arrived and
when the process exited (seconds from its start), then each match's own ``wall_s``
and the busiest worker's sum (:func:`gsscli.tournament.results.busiest_worker_s`):
against the run's wall time, the split ``gss bench`` prints for Table 1. The polling
(every 3 ms) takes a little CPU from the run it watches.
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from gsscli.tournament.folder import RESULTS
from gsscli.tournament.results import busiest_worker_s, read_results


def one_run(config: str, workers: int) -> None:
    """Run ``gss tournament CONFIG --workers N`` once, polling its results; print the timeline."""
    exe = shutil.which("gss")
    base = [exe] if exe else [sys.executable, "-m", "gsscli"]
    with tempfile.TemporaryDirectory(prefix="gss-timeline-") as tmp:
        out = Path(tmp) / "out"
        results = out / RESULTS
        t0 = time.perf_counter()
        with (Path(tmp) / "stderr").open("w+b") as errors:  # a file: a full pipe would stall
            proc = subprocess.Popen([*base, "tournament", config, "--out", str(out),
                                     "--workers", str(workers)],
                                    stdout=subprocess.DEVNULL, stderr=errors)
            folder, seen, marks = None, 0, []
            while proc.poll() is None:
                now = time.perf_counter() - t0
                if folder is None and out.exists():
                    folder = now
                if results.exists():
                    lines = results.read_bytes().count(b"\n")
                    if lines > seen:
                        marks.append(f"{now:.3f}" + (f"×{lines - seen}" if lines - seen > 1
                                                     else ""))
                        seen = lines
                time.sleep(0.003)
            end = time.perf_counter() - t0
            if proc.returncode != 0:
                errors.seek(0)
                sys.exit(f"gss tournament failed ({proc.returncode}):\n{errors.read().decode()}")
        records = list(read_results(results).records.values())
    busiest = busiest_worker_s(records) or 0.0
    print(f"{workers} worker(s): folder at {folder if folder is None else round(folder, 3)} s, "
          f"results at " + ", ".join(marks) + f" s, exit at {end:.3f} s")
    print("  matches' wall_s: " + ", ".join(f"{r['timing']['wall_s']:.3f}" for r in records)
          + f"; the busiest worker's sum {busiest:.3f} s; the rest of the run: "
          f"{end - busiest:.3f} s")

def main() -> None:
    """Parse the command line; time the runs."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config", nargs="?", default="tournaments/paper-table1.yaml")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--runs", type=int, default=1)
    args = parser.parse_args()
    for _ in range(args.runs):
        one_run(args.config, args.workers)


if __name__ == "__main__":
    main()
