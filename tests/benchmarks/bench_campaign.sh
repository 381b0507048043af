#!/bin/sh
# Trials per second of the shipped N-sweep plan with 1 and with 2 jobs, as
# whole `cotransport campaign` processes timed by hyperfine in one run
# (docs/benchmarks.md, "Campaigns"). Usage, from the repository root after
# the README's build:
#   tests/benchmarks/bench_campaign.sh [TRIALS_PER_CELL] [RUNS]
# TRIALS_PER_CELL (default 40) replaces the plan's `trials`, so that a
# benchmark of both job counts takes a minute rather than several.
set -eu
trials=${1:-40}
runs=${2:-3}
root=$(pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed -e "s|\"trials\": [0-9]*|\"trials\": $trials|" -e "s|\"scenario\": \"|\"scenario\": \"$root/assets/campaigns/|" \
  assets/campaigns/box-n-sweep.json > "$work/plan.json"
bin="$root/build/cotransport"
hyperfine -N --runs "$runs" --export-json "$work/times.json" \
  --prepare "rm -rf $work/out" \
  "$bin campaign $work/plan.json --out $work/out --quiet --jobs 1" \
  "$bin campaign $work/plan.json --out $work/out --quiet --jobs 2"
python3 - "$work/times.json" "$work/plan.json" <<'PY'
import json, sys
times = json.load(open(sys.argv[1]))["results"]
plan = json.load(open(sys.argv[2]))
total = plan["trials"] * len(plan["grid"]["robots.count"])
rates = [total / r["mean"] for r in times]
print(f"{total} trials: jobs 1 {rates[0]:.1f} trials/s, jobs 2 {rates[1]:.1f} trials/s, speed-up {rates[1] / rates[0]:.2f}x")
PY
