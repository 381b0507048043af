#!/bin/sh
# Trials per second of two cotransport builds on the shipped N-sweep plan at
# 2 jobs, run interleaved (old, new, old, new, ...) so that both see the same
# load on a shared machine (docs/benchmarks.md, "Worker processes against
# threads"). Prints per run: the build, wall s, user s, sys s (the process
# and its workers) and the load average at its start; then the totals.
# Usage, from the repository root:
#   tests/benchmarks/bench_campaign_engines.sh OLD_COTRANSPORT NEW_COTRANSPORT [TRIALS_PER_CELL] [PAIRS]
set -eu
old=$1
new=$2
trials=${3:-40}
pairs=${4:-6}
root=$(pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
sed -e "s|\"trials\": [0-9]*|\"trials\": $trials|" -e "s|\"scenario\": \"|\"scenario\": \"$root/assets/campaigns/|" \
  assets/campaigns/box-n-sweep.json > "$work/plan.json"
for k in $(seq "$pairs"); do
  for build in old new; do
    if [ "$build" = old ]; then bin=$old; else bin=$new; fi
    rm -rf "$work/out"
    load=$(cut -d' ' -f1 /proc/loadavg)
    /usr/bin/time -f "$build %e %U %S $load" -a -o "$work/times.txt" \
      "$bin" campaign "$work/plan.json" --out "$work/out" --quiet --jobs 2 >/dev/null
  done
done
cat "$work/times.txt"
awk '{ wall[$1] += $2; cpu[$1] += $3 + $4 }
     END { printf "wall old %.2f s, new %.2f s: new/old trials/s %.3f; CPU old %.2f s, new %.2f s: old/new %.3f\n",
                  wall["old"], wall["new"], wall["old"] / wall["new"], cpu["old"], cpu["new"], cpu["old"] / cpu["new"] }' \
  "$work/times.txt"
