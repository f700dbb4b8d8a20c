#!/bin/sh
# A run that fails midway never leaves a partial output that looks complete (issue 8): every
# output is written as NAME.part and renamed at the end, so after a failure the previous
# complete NAME is still there, unchanged. Failures provoked, all deterministic:
#   - the disk fills midway through the trace (NAME.part is a link to /dev/full: the first
#     buffered rows go out, the next write fails) for wmm-sim run, wmm-replay --trace and
#     wmm-replay decode;
#   - wmm-sim run killed (SIGKILL) while it writes its trace: no clean-up runs at all.
# Usage: no_partial_outputs.sh WMM_SIM WMM_REPLAY SCENARIO_DIR WORK_DIR
set -u
sim=$1; replay=$2; scen=$3; w=$4
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$w"; mkdir -p "$w/out"
out=$w/out

# Previous complete outputs (fixed backend, paper law), and a log to replay.
"$sim" run "$scen/slow-tick.json" --out "$out" --controller fixed --wheel-law paper --log "$w/run.wmmlog" --quiet \
  > /dev/null || fail "the first wmm-sim run failed"
"$replay" "$w/run.wmmlog" --trace "$out/replay.csv" > /dev/null || fail "the first wmm-replay failed"
"$replay" decode "$w/run.wmmlog" --csv "$out/decoded.csv" > /dev/null || fail "the first decode failed"
mkdir -p "$w/before"
cp "$out"/* "$w/before/"
same() {  # every earlier output unchanged, no temporary left behind
  for f in "$w/before"/*; do cmp -s "$f" "$out/$(basename "$f")" || fail "$1: $(basename "$f") changed or removed"; done
  for f in "$out"/*.part; do [ -e "$f" ] && fail "$1: $f left behind"; done
  return 0
}

# 1. wmm-sim run, disk full midway through trace.csv (a run that would write other content: pe law).
ln -s /dev/full "$out/trace.csv.part"
"$sim" run "$scen/slow-tick.json" --out "$out" --controller fixed --wheel-law pe --quiet > "$w/1.log" 2>&1
rc=$?
[ $rc -eq 1 ] || fail "wmm-sim run onto a full disk: exit $rc, want 1: $(cat "$w/1.log")"
grep -q "trace.csv.part: write failed" "$w/1.log" || fail "wmm-sim run: no 'write failed' naming the trace: $(cat "$w/1.log")"
same "wmm-sim run, disk full"

# 2. wmm-replay what-if --trace, disk full midway.
ln -s /dev/full "$out/replay.csv.part"
"$replay" "$w/run.wmmlog" --set k1=1.0 --trace "$out/replay.csv" > "$w/2.log" 2>&1
rc=$?
[ $rc -eq 3 ] || fail "wmm-replay --trace onto a full disk: exit $rc, want 3: $(cat "$w/2.log")"
grep -q "replay.csv: write failed" "$w/2.log" || fail "wmm-replay: no 'write failed' naming the trace: $(cat "$w/2.log")"
same "wmm-replay --trace, disk full"

# 3. wmm-replay decode, disk full midway.
ln -s /dev/full "$out/decoded.csv.part"
"$replay" decode "$w/run.wmmlog" --csv "$out/decoded.csv" > "$w/3.log" 2>&1
rc=$?
[ $rc -eq 3 ] || fail "wmm-replay decode onto a full disk: exit $rc, want 3: $(cat "$w/3.log")"
grep -q "decoded.csv: write failed" "$w/3.log" || fail "decode: no 'write failed' naming the CSV: $(cat "$w/3.log")"
same "wmm-replay decode, disk full"

# 4. wmm-sim run killed while writing its trace (a run of minutes: 20,000 plant sub-steps a tick).
"$sim" run "$scen/slow-tick.json" --out "$out" --controller double --substeps 20000 --quiet > /dev/null 2>&1 &
pid=$!
i=0
while [ ! -s "$out/trace.csv.part" ]; do
  i=$((i + 1)); [ $i -le 600 ] || { kill -9 $pid; fail "wmm-sim never started its trace"; }
  kill -0 $pid 2>/dev/null || fail "wmm-sim ended before it was killed"
  sleep 0.1
done
kill -9 $pid
wait $pid 2>/dev/null
[ -s "$out/trace.csv.part" ] || fail "the killed run left no trace.csv.part (did it finish before the kill?)"
rm -f "$out/trace.csv.part" "$out/summary.json.part"  # a killed program cleans nothing up; .part does not look complete
same "wmm-sim run, killed"
echo "no partial outputs: 4 failed runs, every earlier output intact"
