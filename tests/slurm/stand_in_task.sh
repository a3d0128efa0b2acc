#!/bin/bash
# Stands in for `cddr sweep run-case DIR` in the Slurm backend's tests:
#   stand_in_task.sh OUT FAIL_INDEX SLEEP_INDEX --index I --count M
# records "I M <array task id>" in OUT/ran_I, then exits 3 if I is
# FAIL_INDEX, sleeps 300 s if I is SLEEP_INDEX (to be cancelled or timed
# out by Slurm), and exits 0 otherwise.
set -eu
out=$1 fail=$2 sleep_at=$3
[ "$4" = --index ] && [ "$6" = --count ] || { echo "usage: $0 OUT FAIL SLEEP --index I --count M" >&2; exit 2; }
index=$5 count=$7
echo "$index $count ${SLURM_ARRAY_TASK_ID:-none}" >"$out/ran_$index"
if [ "$index" = "$fail" ]; then exit 3; fi
if [ "$index" = "$sleep_at" ]; then sleep 300; fi
exit 0
