#!/usr/bin/env bash
# The Slurm path end to end: start a single-node cluster, run
#   cotransport campaign slurm PLAN --out DIR --tasks 3 --submit
# wait until the array and the merge have left the queue (polling squeue:
# `sbatch --wait` polls far more slowly), and require DIR/results.csv to be
# byte for byte the results.csv (and summary.json) of a local run of the
# same plan; then delete one shard and resubmit that task alone, as the
# docs say.
#
#   campaign_slurm_test.sh COTRANSPORT PLAN WORK_DIR
#
# DIR has a space and a quote in its name, so that the scripts' quoting is
# tried by bash and sbatch for real. Exits 77 (CTest's "skipped") where
# slurmctld is not installed, except where COTRANSPORT_REQUIRE_ALL_TESTS is
# set (as .ci/run sets it): then 1. On a failure it prints the jobs' state,
# their logs and the daemons' logs.
set -euo pipefail
(($# == 3)) || {
  echo "usage: $0 COTRANSPORT PLAN WORK_DIR" >&2
  exit 2
}
cotransport=$1
plan=$2
work=$3
here=$(cd "$(dirname "$0")" && pwd)
# The script users start a cluster of their own machine with (README, docs/campaign-format.md).
cluster_helper=$here/../../scripts/slurm-single-node-cluster.sh

source "$here/../../scripts/skip-test.sh"
export PATH=$PATH:/usr/sbin:/sbin  # where Debian puts the daemons
command -v slurmctld >/dev/null 2>&1 || skip "no slurmctld installed (Debian packages slurmctld slurmd slurm-client munge)"

rm -rf "$work"
mkdir -p "$work"
# The cluster's folder is short and under /tmp whatever WORK_DIR is: munged's
# socket path must fit a Unix socket's 108 bytes.
cluster=$(mktemp -d /tmp/cotransport-slurm.XXXXXX)
local_dir=$work/local
slurm_dir="$work/on slurm 'shared'"
trap '"$cluster_helper" stop "$cluster"; rm -rf "$cluster"' EXIT
trap 'exit 1' INT TERM HUP  # so that the EXIT trap stops the cluster then too

fail() {
  echo "FAIL: $1" >&2
  echo "---- squeue" >&2
  squeue >&2 || true
  for id in ${array_id:-} ${merge_id:-}; do
    echo "---- scontrol show job $id" >&2
    scontrol show job "$id" >&2 || true
  done
  local log
  for log in "$slurm_dir"/slurm/*.log "$cluster"/log/*; do
    [ -f "$log" ] || continue
    echo "---- $log" >&2
    tail -n 30 "$log" >&2
  done
  exit 1
}

# Milliseconds since $1 (a `date +%s%N`).
elapsed() { echo "$((($(date +%s%N) - $1) / 1000000)) ms"; }

started=$(date +%s%N)
SLURM_CONF=$("$cluster_helper" start "$cluster")
export SLURM_CONF
echo "cluster up in $(elapsed "$started"): $(sinfo -h -o '%P %D node, %c CPUs, %T')"

"$cotransport" campaign "$plan" --out "$local_dir" --jobs 2 >/dev/null || fail "the local campaign failed"

submitted=$(date +%s%N)
output=$("$cotransport" campaign slurm "$plan" --out "$slurm_dir" --tasks 3 --submit) ||
  fail "campaign slurm --submit failed: $output"
echo "$output"
array_id=$(sed -n 's/^submitted campaign.sbatch as job \([0-9]*\).*/\1/p' <<<"$output")
merge_id=$(sed -n 's/^submitted merge.sbatch as job \([0-9]*\).*/\1/p' <<<"$output")
[[ -n $array_id && -n $merge_id ]] || fail "campaign slurm printed no job ids"

# The cluster is this test's alone, so an empty queue means the jobs are done.
wait_for_queue() {
  for _ in $(seq 1200); do
    squeue -h -o %i | grep -q . || return 0
    sleep 0.1
  done
  fail "the jobs were still queued after 120 s"
}

# $1 the merge job's id: it completed, and results.csv is the local run's.
check_results() {
  local state
  state=$(scontrol show job "$1" | sed -n 's/.*JobState=\([A-Z_]*\).*/\1/p')
  [ "$state" = COMPLETED ] || fail "the merge job $1 ended $state"
  cmp "$local_dir/results.csv" "$slurm_dir/results.csv" ||
    fail "results.csv from Slurm differs from the local run's"
  cmp "$local_dir/summary.json" "$slurm_dir/summary.json" ||
    fail "summary.json from Slurm differs from the local run's"
}

wait_for_queue
echo "array and merge done in $(elapsed "$submitted")"
check_results "$merge_id"
shards=$(find "$slurm_dir/shards" -name 'shard-*-of-3.csv' | wc -l)
((shards == 3)) || fail "expected 3 shard files, found $shards"
echo "results.csv and summary.json from 3 Slurm shards equal the local run's ($(wc -l <"$local_dir/results.csv") lines)"

# A lost shard, resubmitted as docs/campaign-format.md says: an array of
# that task alone, and the merge after it.
rm "$slurm_dir/shards/shard-1-of-3.csv" "$slurm_dir/results.csv"
array_id=$(sbatch --parsable --array=1 "$slurm_dir/campaign.sbatch") || fail "resubmitting shard 1 failed"
merge_id=$(sbatch --parsable --dependency=afterok:"$array_id" "$slurm_dir/merge.sbatch") ||
  fail "resubmitting the merge failed"
wait_for_queue
[ -f "$slurm_dir/shards/shard-1-of-3.csv" ] || fail "the resubmitted task did not write shard 1 of 3"
check_results "$merge_id"
echo "shard 1 resubmitted alone: the results equal the local run's again"
