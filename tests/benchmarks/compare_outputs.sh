#!/bin/sh
# Byte-for-byte comparison of two builds' outputs (docs/benchmarks.md,
# "Bullet's integrator without the world"): every shipped scenario and
# test scenario run by each binary with `run --no-video`, and every
# shipped campaign plan (its trials cut to a few per cell) run by each,
# then each trajectory and campaign file `cmp`ed. Usage, from the
# repository root after the README's build:
#   tests/benchmarks/compare_outputs.sh BASELINE_BINARY [NEW_BINARY] [TRIALS_PER_CELL]
# Prints one line per file and exits 1 if any differs.
set -eu
old=$1
new=${2:-build/cotransport}
trials=${3:-5}
root=$(pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
status=0
compare() {  # compare DIR_OLD DIR_NEW: every file the old run wrote
  for f in $(cd "$1" && find . -type f \( -name '*.json' -o -name '*.csv' \) | sort); do
    if cmp -s "$1/$f" "$2/$f"; then echo "same     $f"; else echo "DIFFERS  $f"; status=1; fi
  done
}
# Scenarios: shipped, plug-in (needs build/my-pd) and the tests' own.
for s in assets/scenarios/*.json assets/scenarios/plugin/*.json tests/plugins/*.json; do
  name=$(basename "$s" .json)
  for side in old new; do
    bin=$old; [ $side = new ] && bin=$new
    if ! "$bin" run "$s" --no-video --quiet --out "$work/$side/$name" > "$work/$side-$name.log" 2>&1; then
      echo "run failed ($side): $s (see below)"; tail -3 "$work/$side-$name.log"
    fi
  done
  # The site's files name the run, not the physics: the trajectory is what counts.
  compare "$work/old/$name" "$work/new/$name"
done
# Campaigns: each shipped plan with `trials` cut, 2 jobs.
for p in assets/campaigns/*.json; do
  grep -q '"format": "cotransport.campaign/1"' "$p" || continue
  name=$(basename "$p" .json)
  sed -e "s|\"trials\": [0-9]*|\"trials\": $trials|" -e "s|\"scenario\": \"|\"scenario\": \"$root/assets/campaigns/|" \
    "$p" > "$work/$name.plan.json"
  for side in old new; do
    bin=$old; [ $side = new ] && bin=$new
    "$bin" campaign "$work/$name.plan.json" --out "$work/c$side/$name" --quiet --jobs 2 > "$work/c$side-$name.log" 2>&1 ||
      { echo "campaign failed ($side): $p"; tail -3 "$work/c$side-$name.log"; }
  done
  compare "$work/cold/$name" "$work/cnew/$name"
done
exit $status
