"""Soak test of ``gss tournament``: many very short matches, random kill -9 and
Ctrl-C of the run, ``--resume`` after each, until the tournament is complete.

Usage::

    python scripts/soak.py                       # 1000 matches, 10 stops, all cores
    python scripts/soak.py --matches 60 --stops 3 --workers 2 --half-length 2
    python scripts/soak.py --out /tmp/soak --keep # keep the output folder to look at

Each cycle starts ``python -m gsscli tournament CONFIG --out DIR --json [--resume]``
in its own session, waits until a random number of new matches is in
``results.jsonl``, then either kills the parent alone with SIGKILL (a crash; its
forkserver, resource tracker and workers must then go by themselves) or sends
SIGINT to the whole process group (a terminal's Ctrl-C; the run must end with exit
130). After ``--stops`` stops, a last ``--resume`` runs to the end (exit 0).

Checks, each printed with its figures:

- ``results.jsonl`` holds exactly the plan's matches, each once (no match lost,
  none duplicated), every line a valid record of this tournament;
- no process of a killed run is left behind (its whole session is gone);
- the parent's memory is flat while it plays: its resident set size (VmRSS, sampled
  every 50 ms together with the number of matches written) is reported per cycle with
  its maximum; over the matches of the last, longest cycle (after a warm-up of 5% of
  them) a least-squares line of RSS against matches written may rise by no more than
  ``--rss-slack-mb`` (default 25 MB) from its first match to its last. The final
  summary (which reads every result and imports scipy) comes after play and is
  reported, not judged.

Exit status 0 when every check holds, 1 otherwise. Linux only (/proc).
"""

from __future__ import annotations

import argparse
import json
import os
import random
import signal
import subprocess
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path
from typing import Any

CONFIG = """\
name: soak
teams:
  - {{name: GSS, strategy: gss}}
  - {{name: Greedy, strategy: greedy}}
  - {{name: Random, strategy: random}}
round_robin: true
matches: {per_pairing}
seed: {seed}
match: {{half_length_s: {half}, halves: 2}}
"""
PAIRINGS = 3  # the round robin of three teams


def _rss_kb(pid: int) -> int | None:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    except (OSError, ValueError):
        return None
    return None


def _session(sid: int) -> list[int]:
    """Live processes of session ``sid`` (zombies excluded)."""
    found = []
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        if fields[0] != "Z" and int(fields[3]) == sid:
            found.append(int(entry.name))
    return found


def _lines(path: Path) -> int:
    try:
        return path.read_bytes().count(b"\n")
    except FileNotFoundError:
        return 0


def _cycle(cmd: list[str], results: Path, stop_after: int | None, how: str,
           cwd: Path) -> dict[str, Any]:
    """One run of ``cmd``; stopped by ``how`` once ``stop_after`` new lines are written
    (None: run to the end). Returns its exit code, RSS samples and leftovers."""
    start_lines = _lines(results)
    out_file, err_file = cwd / "stdout.txt", cwd / "stderr.txt"  # a pipe could fill up
    with out_file.open("w") as out, err_file.open("w") as err:
        proc = subprocess.Popen(cmd, cwd=cwd, stdout=out, stderr=err, start_new_session=True)
    samples: list[tuple[int, int]] = []  # (new lines written, RSS kB)
    stopped = False
    t0 = time.monotonic()
    try:
        while proc.poll() is None:
            rss = _rss_kb(proc.pid)
            written = _lines(results) - start_lines
            if rss is not None:
                samples.append((written, rss))
            if stop_after is not None and not stopped and written >= stop_after:
                if how == "kill":
                    os.kill(proc.pid, signal.SIGKILL)
                else:
                    os.killpg(proc.pid, signal.SIGINT)
                stopped = True
            time.sleep(0.05)
        proc.wait(timeout=300)
        stdout, stderr = out_file.read_text(), err_file.read_text()
        deadline = time.monotonic() + 20
        while (left := _session(proc.pid)) and time.monotonic() < deadline:
            time.sleep(0.1)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        try:
            os.killpg(proc.pid, signal.SIGKILL)  # leave nothing behind, even on failure
        except ProcessLookupError:
            pass
    return {"how": how if stopped else "to the end", "rc": proc.returncode,
            "new_lines": _lines(results) - start_lines, "wall_s": time.monotonic() - t0,
            "rss_kb": samples, "left_behind": left, "stdout": stdout, "stderr": stderr}


def _max_mb(samples: list[tuple[int, int]]) -> float:
    return max((kb for _, kb in samples), default=0) / 1024


def _play_growth_mb(samples: list[tuple[int, int]], matches: int) -> dict[str, Any] | None:
    """The least-squares rise of RSS (MB) over the matches of one cycle, warm-up left out;
    None when there are too few samples to say."""
    warm = max(2, matches // 20)
    play = [(n, kb) for n, kb in samples if warm <= n < matches]
    if matches < 40 or len(play) < 10 or len({n for n, _ in play}) < 3:
        return None
    mean_n = sum(n for n, _ in play) / len(play)
    mean_kb = sum(kb for _, kb in play) / len(play)
    var = sum((n - mean_n) ** 2 for n, _ in play)
    slope = sum((n - mean_n) * (kb - mean_kb) for n, kb in play) / var  # kB per match
    return {"matches": matches - warm, "samples": len(play),
            "rise_mb": slope * (matches - warm) / 1024,
            "play_max_mb": max(kb for _, kb in play) / 1024,
            "summary_max_mb": max((kb for n, kb in samples if n >= matches), default=0) / 1024}


def check_results(out: Path) -> dict[str, Any]:
    """Every planned (pairing, match) exactly once in results.jsonl, nothing else."""
    manifest = json.loads((out / "manifest.json").read_text())
    planned = {(p["index"], m) for p in manifest["plan"]["pairings"]
               for m in range(p["matches"])}
    seen: Counter[tuple[int, int]] = Counter()
    bad = 0
    for line in (out / "results.jsonl").read_text(encoding="utf-8").splitlines():
        try:
            rec = json.loads(line)
            seen[(rec["pairing"], rec["match"])] += 1
        except (ValueError, KeyError, TypeError):
            bad += 1
    missing = sorted(planned - set(seen))
    extra = sorted(set(seen) - planned)
    dup = sorted(k for k, n in seen.items() if n > 1)
    rejected = _lines(out / "rejected.jsonl")
    return {"planned": len(planned), "lines": sum(seen.values()) + bad, "missing": missing,
            "duplicated": dup, "unplanned": extra, "bad_lines": bad,
            "torn_lines_set_aside": rejected, "status": manifest["status"],
            "runs": len(manifest["runs"])}


def soak(matches: int = 1000, stops: int = 10, workers: int | None = None,
         half_length: float = 2.0, seed: int = 1, out: Path | None = None,
         rss_slack_mb: float = 25.0, verbose: bool = True) -> dict[str, Any]:
    """Run the soak (see the module doc); return a report with ``ok``."""
    rng = random.Random(seed)
    per_pairing = -(-matches // PAIRINGS)
    per_pairing += per_pairing % 2  # the paired design needs an even count
    work = Path(tempfile.mkdtemp(prefix="gss-soak-")) if out is None else out.parent
    work.mkdir(parents=True, exist_ok=True)
    out = out if out is not None else work / "out"
    cfg = work / "soak.yaml"
    cfg.write_text(CONFIG.format(per_pairing=per_pairing, seed=seed, half=half_length),
                   encoding="utf-8")
    total = per_pairing * PAIRINGS
    base = [sys.executable, "-m", "gsscli", "tournament", str(cfg), "--out", str(out), "--json"]
    if workers:
        base += ["--workers", str(workers)]
    results = out / "results.jsonl"
    cycles: list[dict[str, Any]] = []
    problems: list[str] = []
    say = print if verbose else (lambda *a, **k: None)
    say(f"soak: {total} matches ({PAIRINGS} pairings x {per_pairing}), {stops} stops, "
        f"half_length_s {half_length}, in {out}")
    for i in range(stops + 1):
        last = i == stops
        remaining = total - _lines(results)
        stop_after = None if last else rng.randint(1, max(1, remaining // (stops - i + 1)))
        how = rng.choice(["kill", "sigint"])
        cmd = base + (["--resume"] if out.exists() and (out / "manifest.json").exists() else [])
        c = _cycle(cmd, results, stop_after, how, work)
        cycles.append(c)
        rss = [kb for _, kb in c["rss_kb"]]
        say(f"  cycle {i + 1}: {c['how']:10s} rc {c['rc']:4d}  +{c['new_lines']:4d} lines  "
            f"{c['wall_s']:6.1f} s  parent RSS max {max(rss, default=0) / 1024:6.1f} MB "
            f"({len(rss)} samples)")
        if c["left_behind"]:
            problems.append(f"cycle {i + 1}: processes left behind: {c['left_behind']}")
        if c["how"] == "sigint" and c["rc"] != 130:
            problems.append(f"cycle {i + 1}: Ctrl-C ended with exit {c['rc']}, not 130: "
                            f"{c['stderr'][-500:]}")
        if c["how"] == "kill" and c["rc"] != -signal.SIGKILL:
            problems.append(f"cycle {i + 1}: kill -9 ended with {c['rc']}")
        if c["how"] == "to the end" and not last and c["rc"] != 0:
            problems.append(f"cycle {i + 1}: ended by itself with exit {c['rc']}: "
                            f"{c['stderr'][-500:]}")
            break
        if last and c["rc"] != 0:
            problems.append(f"last cycle: exit {c['rc']}: {c['stderr'][-1000:]}")
        if c["how"] == "to the end" and c["rc"] == 0:
            break
    check = check_results(out)
    for key in ("missing", "duplicated", "unplanned"):
        if check[key]:
            problems.append(f"{len(check[key])} {key} match(es): {check[key][:10]}")
    if check["bad_lines"]:
        problems.append(f"{check['bad_lines']} unreadable line(s) in the final results.jsonl")
    if check["status"] != "complete":
        problems.append(f"manifest status is {check['status']}, not complete")
    growth = _play_growth_mb(cycles[-1]["rss_kb"], cycles[-1]["new_lines"])
    if growth is not None and growth["rise_mb"] > rss_slack_mb:
        problems.append(f"parent RSS rose {growth['rise_mb']:.1f} MB over the "
                        f"{growth['matches']} matches of the last cycle (more than "
                        f"{rss_slack_mb} MB)")
    report = {
        "ok": not problems, "problems": problems, "matches": total, "stops": len(cycles) - 1,
        "check": check,
        "rss_max_mb": max(_max_mb(c["rss_kb"]) for c in cycles),
        "rss_last_cycle": growth,
        "cycles": [{k: v for k, v in c.items() if k not in ("rss_kb", "stdout", "stderr")}
                   | {"rss_max_mb": _max_mb(c["rss_kb"])} for c in cycles],
        "out": str(out),
    }
    say(f"results: {check['lines']} lines for {check['planned']} planned matches; missing "
        f"{len(check['missing'])}, duplicated {len(check['duplicated'])}, unplanned "
        f"{len(check['unplanned'])}; torn lines set aside {check['torn_lines_set_aside']}; "
        f"{check['runs']} runs in the manifest")
    if growth is None:
        say(f"memory: parent RSS max {report['rss_max_mb']:.1f} MB over all cycles; the last "
            "cycle was too short to judge")
    else:
        say(f"memory: parent RSS max {report['rss_max_mb']:.1f} MB over all cycles; in the "
            f"last cycle {growth['play_max_mb']:.1f} MB max while playing "
            f"{growth['matches']} matches, a fitted rise of {growth['rise_mb']:+.2f} MB "
            f"from first to last ({growth['samples']} samples); "
            f"{growth['summary_max_mb']:.1f} MB max while summarising")
    say("OK" if report["ok"] else "FAILED:\n  " + "\n  ".join(problems))
    return report


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--matches", type=int, default=1000, help="matches in all (>= 6)")
    ap.add_argument("--stops", type=int, default=10, help="kill -9 / Ctrl-C stops")
    ap.add_argument("--workers", type=int, default=None, help="--workers of each run")
    ap.add_argument("--half-length", type=float, default=2.0, help="half_length_s")
    ap.add_argument("--seed", type=int, default=1, help="tournament seed and stop timing")
    ap.add_argument("--out", type=Path, default=None, help="output folder (new)")
    ap.add_argument("--rss-slack-mb", type=float, default=25.0)
    ap.add_argument("--json", action="store_true", help="also print the report as JSON")
    args = ap.parse_args()
    report = soak(args.matches, args.stops, args.workers, args.half_length, args.seed,
                  args.out, args.rss_slack_mb)
    if args.json:
        print(json.dumps(report, indent=2))
    return 0 if report["ok"] else 1


if __name__ == "__main__":
    sys.exit(main())
