#!/usr/bin/env bash
# tools/sweep-slurm on a live single-node Slurm (issue 18): tools/local-slurm starts munged,
# slurmctld and slurmd on 127.0.0.1 from a slurm.conf in a folder under /tmp; a 200-run sweep
# (sweeps/ci-slurm.json) goes in as 4 array tasks and its merged runs.csv must equal the unsharded
# sweep's byte for byte. A second submission, the node drained so nothing starts yet, has task 1
# cancelled while pending and task 2 made to fail (a file where its output folder goes): the
# merge job is cancelled by Slurm, the merge refuses naming shards 1 and 2 and their runs,
# --resume resubmits exactly those two shards, and the result is checked again. The daemons are
# stopped by pid and their folder removed on any exit; one left by a run killed midway (a CTest
# timeout) is stopped first. Not root, or Slurm/munge missing: exit 77 (CTest: skipped).
# Usage: sweep_slurm.sh REPO WMM_SIM WORK_DIR
set -euo pipefail
repo=$1 sim=$2 w=$3
fail() { echo "FAIL: $*"; exit 1; }
ls_=$repo/tools/local-slurm
ss() { "$repo/tools/sweep-slurm" "$@"; }

if ! why=$("$ls_" check 2>&1); then
  echo "SKIPPED: $why"
  exit 77
fi
mkdir -p "$w"
if [[ -f $w/slurm-dir ]]; then "$ls_" stop "$(cat "$w/slurm-dir")"; fi
rm -rf "$w/out"
mkdir -p "$w/out"
sl=$(mktemp -d /tmp/wmm-slurm.XXXXXX)
echo "$sl" > "$w/slurm-dir"
trap '"$ls_" stop "$sl"; rm -f "$w/slurm-dir"' EXIT
trap 'exit 1' INT TERM
"$ls_" start "$sl" --cpus 2
export SLURM_CONF=$sl/slurm.conf
t0=$SECONDS

sweep=$repo/sweeps/ci-slurm.json
"$sim" sweep "$sweep" --out "$w/out/whole" --jobs 2 -q > /dev/null
whole=$w/out/whole/runs.csv
# The reference itself: a header and runs 0..199 in order.
awk -F, 'NR > 1 && $1 != NR - 2 { bad = 1 } END { exit bad || NR != 201 }' "$whole" || fail "the unsharded runs.csv is not runs 0..199"

array_of() { python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["submissions"][int(sys.argv[2])]["array"])' "$1/slurm/jobs.json" "$2"; }

# 1. Four tasks, merged: identical to the unsharded sweep.
a=$w/out/a
ss "$sweep" --out "$a" --tasks 4 --wmm-sim "$sim" | tee "$w/a.log"
grep -q "200 runs of .* as 4 tasks" "$w/a.log" || fail "submission: $(cat "$w/a.log")"
rc=0; ss --status "$a" --wait > "$w/a.status" || rc=$?
cat "$w/a.status"
[[ $rc -eq 0 ]] || fail "status after the first submission: exit $rc, want 0 (complete)"
grep -q "^tasks: 4 done, 0 running, 0 pending, 0 failed$" "$w/a.status" || fail "status: not 4 tasks done"
grep -q "^runs completed: 200 of 200$" "$w/a.status" || fail "status: not 200 runs completed"
for i in 0 1 2 3; do
  [[ $(wc -l < "$a/shard-$i/runs.csv") -eq 51 ]] || fail "shard-$i/runs.csv: not 50 runs"
done
cmp "$a/all/runs.csv" "$whole" || fail "merged runs.csv differs from the unsharded sweep's"
echo "[$((SECONDS - t0)) s] 4 array tasks merged: runs.csv identical to the unsharded sweep's"

# 2. Task 1 cancelled before it starts, task 2 failing; the merge never runs.
b=$w/out/b
scontrol update NodeName=localhost State=DRAIN Reason=wmm-test
ss "$sweep" --out "$b" --tasks 4 --wmm-sim "$sim" > "$w/b.log"
arr=$(array_of "$b" 0)
rc=0; ss --resume "$b" > "$w/b.early" 2>&1 || rc=$?
[[ $rc -eq 1 ]] && grep -q "still pending or running" "$w/b.early" || fail "--resume while tasks are pending: exit $rc: $(cat "$w/b.early")"
scancel "${arr}_1"
: > "$b/shard-2"  # wmm-sim cannot create its output folder there
scontrol update NodeName=localhost State=RESUME
rc=0; ss --status "$b" --wait > "$w/b.status" || rc=$?
cat "$w/b.status"
[[ $rc -eq 1 ]] || fail "status with a cancelled and a failed task: exit $rc, want 1 (incomplete)"
grep -q "^tasks: 2 done, 0 running, 0 pending, 2 failed$" "$w/b.status" || fail "status: not 2 done, 2 failed"
grep -q "^  shard 1: never started" "$w/b.status" || fail "status: shard 1 not reported as never started"
grep -q "^  shard 2: failed.*exit status 1" "$w/b.status" || fail "status: shard 2 not reported failed with exit status 1"
grep -q "^merge: .*cancelled by Slurm.*DependencyNeverSatisfied" "$w/b.status" || fail "status: the merge was not cancelled by Slurm"
grep -qF "missing runs: 100, shards 1/4 (50 runs: 1, 5, 9, ..., 197); 2/4 (50 runs: 2, 6, 10, ..., 198)" "$w/b.status" \
  || fail "status: missing runs not named"
[[ ! -e $b/all/runs.csv ]] || fail "a merged runs.csv exists although two tasks did not succeed"
rc=0; "$sim" sweep-merge "$b"/shard-{0,1,2,3} --out "$b/all" > "$w/b.merge" 2>&1 || rc=$?
cat "$w/b.merge"
[[ $rc -eq 1 ]] || fail "the merge of an incomplete sweep: exit $rc, want 1"
grep -qF "shards hold 100 of the sweep's 200 runs; missing shards: 1/4 (50 runs: 1, 5, 9, ..., 197); 2/4 (50 runs: 2, 6, 10, ..., 198)" \
  "$w/b.merge" || fail "the merge does not name the missing runs"
[[ ! -e $b/all/runs.csv ]] || fail "the refused merge wrote runs.csv"
echo "[$((SECONDS - t0)) s] task 1 cancelled, task 2 failed: merge cancelled by Slurm, merge by hand refused"

# 3. --resume: only shards 1 and 2 again, then the merge.
rm "$b/shard-2"
sum0=$(sha256sum < "$b/shard-0/sweep.json")
ss --resume "$b" | tee "$w/b.resume"
grep -q "resubmitting 2 of 4 shards" "$w/b.resume" || fail "--resume did not resubmit 2 shards"
rc=0; ss --status "$b" --wait > "$w/b.status2" || rc=$?
cat "$w/b.status2"
[[ $rc -eq 0 ]] || fail "status after --resume: exit $rc, want 0"
arr2=$(array_of "$b" 1)
ran=$(cd "$b/slurm/logs" && ls shard-*."$arr2".out | tr '\n' ' ')
[[ $ran == "shard-1.$arr2.out shard-2.$arr2.out " ]] || fail "the resumed array ran: $ran, want shards 1 and 2"
[[ $(sha256sum < "$b/shard-0/sweep.json") == "$sum0" ]] || fail "--resume reran shard 0"
cmp "$b/all/runs.csv" "$whole" || fail "runs.csv after --resume differs from the unsharded sweep's"
ss --resume "$b" | grep -q "nothing to resume" || fail "--resume of a complete sweep did something"
echo "[$((SECONDS - t0)) s] --resume of shards 1 and 2: runs.csv identical to the unsharded sweep's"
echo "slurm sweep test passed in $((SECONDS - t0)) s after the daemons started"
rm -rf "$w/out"
