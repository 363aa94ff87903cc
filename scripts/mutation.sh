#!/usr/bin/env bash
# Occasional mutation testing with mutmut 3 (pip install -e '.[mutation]'); not part of CI.
#
#   scripts/mutation.sh [GROUP ...]      GROUP: model | stats | runner (default: all three)
#
# Each group mutates its modules and runs only the test files that exercise them
# (mutmut then narrows every mutant to the tests that call the mutated function):
#
#   model   gsscli/model/{scoring,dribble,filters,decision,rules}.py   tests/model
#   stats   gsscli/tournament/analysis/{stats,ratings}.py
#           tests/tournament/test_stats.py tests/tournament/test_report.py
#   runner  gsscli/tournament/{runner,results}.py
#           tests/tournament/test_tournament_run.py tests/tournament/test_tournament_results.py
#
# A group runs in a scratch copy of the project, build/mutation/<group>/ (the repo's
# [tool.mutmut] section is replaced there by the group's), so groups do not share
# mutmut's cache. Results: build/mutation/<group>/results.txt (one line per
# mutant that was not killed) and a per-module killed/survived/timeout table on stdout;
# `cd build/mutation/<group> && mutmut show <name>` shows a mutant's diff.
# MUTMUT_CHILDREN (default 2) is mutmut's --max-children; MUTATE="file ..." mutates
# only those files of the group (with the group's tests), in its own scratch folder.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT=$PWD
CHILDREN=${MUTMUT_CHILDREN:-2}
GROUPS_TO_RUN=("$@")
[ ${#GROUPS_TO_RUN[@]} -gt 0 ] || GROUPS_TO_RUN=(model stats runner)

group_files() {
  case "$1" in
    model) echo '"gsscli/model/scoring.py", "gsscli/model/dribble.py", "gsscli/model/filters.py", "gsscli/model/decision.py", "gsscli/model/rules.py"' ;;
    stats) echo '"gsscli/tournament/analysis/stats.py", "gsscli/tournament/analysis/ratings.py"' ;;
    runner) echo '"gsscli/tournament/runner.py", "gsscli/tournament/results.py"' ;;
    *) echo "unknown group '$1' (model, stats, runner)" >&2; exit 2 ;;
  esac
}
# Extra pytest arguments of a group's runs: the model group leaves out its one slow
# test (a 4000-sample Monte Carlo agreement, 11 of the 15 s of tests/model), run by
# the normal suite; without it every surviving model mutant costs 4x as long.
group_args() {
  case "$1" in
    model) echo ', "--deselect", "tests/model/test_decision.py::test_montecarlo_filter_agrees_with_the_gaussian_one_where_no_dribbling_is_needed"' ;;
    *) echo '' ;;
  esac
}
group_tests() {
  case "$1" in
    model) echo '"tests/model"' ;;
    stats) echo '"tests/tournament/test_stats.py", "tests/tournament/test_report.py"' ;;
    runner) echo '"tests/tournament/test_tournament_run.py", "tests/tournament/test_tournament_results.py"' ;;
  esac
}

for group in "${GROUPS_TO_RUN[@]}"; do
  files=$(group_files "$group")
  tests=$(group_tests "$group")
  args=$(group_args "$group")
  work="$ROOT/build/mutation/$group"
  if [ -n "${MUTATE:-}" ]; then  # e.g. MUTATE=gsscli/model/scoring.py: part of a group
    files=$(printf '"%s", ' $MUTATE)
    files=${files%, }
    work="$work-$(echo "$MUTATE" | tr ' /' '__')"
  fi
  rm -rf "$work"
  mkdir -p "$work"
  cp -r gsscli tests configs kick_tables tournaments examples README.md "$work"/
  find "$work" -name __pycache__ -prune -exec rm -rf {} +
  # The project's pyproject.toml, its [tool.mutmut] table swapped for the group's.
  python - "$ROOT/pyproject.toml" "$work/pyproject.toml" "$files" "$tests" "$args" <<'PY'
import re, sys
src, dst, files, tests, args = sys.argv[1:]
text = open(src, encoding="utf-8").read()
text = re.sub(r"(?ms)^\[tool\.mutmut\]\n.*?(?=^\[)", "", text)
text += f"""
[tool.mutmut]
source_paths = ["gsscli"]
only_mutate = [{files}]
also_copy = ["configs", "kick_tables", "tournaments", "examples"]
pytest_add_cli_args = ["-p", "no:cacheprovider", "-q"{args}]
pytest_add_cli_args_test_selection = [{tests}]
"""
open(dst, "w", encoding="utf-8").write(text)
PY
  echo "== mutmut: $group ($(date -u +%FT%TZ), commit $(git rev-parse --short HEAD))"
  start=$(date +%s)
  (cd "$work" && env -u PYTHONPATH mutmut run --max-children "$CHILDREN" > run.log 2>&1) || {
    echo "mutmut run failed for $group; see $work/run.log" >&2; tail -20 "$work/run.log" >&2; exit 1; }
  echo "   $(( $(date +%s) - start )) s"
  (cd "$work" && env -u PYTHONPATH mutmut results --all true > results_all.txt 2>&1 || true)
  (cd "$work" && env -u PYTHONPATH mutmut results > results.txt 2>&1 || true)
  # results_all.txt lines: "    gsscli.model.scoring.x_gss__mutmut_12: killed"
  python - "$work/results_all.txt" <<'PY'
import collections, re, sys
counts = collections.defaultdict(collections.Counter)
for line in open(sys.argv[1], encoding="utf-8"):
    m = re.match(r"\s*([\w.]+?)\.x.*__mutmut_\d+: (.+)$", line.rstrip())
    if m:
        counts[m.group(1)][m.group(2).strip()] += 1
print(f"   {'module':40} {'killed':>7} {'survived':>9} {'timeout':>8} {'other':>6} {'score':>6}")
for mod, c in sorted(counts.items()):
    k, s, t = c["killed"], c["survived"], c["timeout"]
    other = sum(c.values()) - k - s - t
    total = sum(c.values())
    print(f"   {mod:40} {k:7} {s:9} {t:8} {other:6} {100 * (k + t) / max(total, 1):5.1f}%")
PY
done
