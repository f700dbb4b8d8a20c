#!/usr/bin/env bash
# tools/sweep-slurm without a Slurm: --dry-run prints both scripts (valid bash, the array of N
# tasks, the shard of each, the merge's dependency, the options given) and writes nothing; bad
# input is refused with what is wrong, before anything is written or submitted.
# Usage: sweep_slurm_cli.sh REPO WMM_SIM WORK_DIR
set -uo pipefail
repo=$1 sim=$2 w=$3
fail() { echo "FAIL: $*"; exit 1; }
ss() { "$repo/tools/sweep-slurm" "$@"; }
rm -rf "$w"; mkdir -p "$w"
sweep=$repo/sweeps/ci-slurm.json

ss "$sweep" --out "$w/dry" --tasks 4 --partition short --time 0:10:00 --wmm-sim "$sim" --dry-run > "$w/dry.txt" \
  || fail "--dry-run: exit $?: $(cat "$w/dry.txt")"
[[ ! -e $w/dry ]] || fail "--dry-run wrote $w/dry"
for want in "#SBATCH --array=0-3" "#SBATCH --partition=short" "#SBATCH --time=0:10:00" "n=4" \
  '--shard "$i/$n"' "#SBATCH --kill-on-invalid-dep=yes" "--dependency=afterok:ARRAY_JOB_ID" \
  "env -i PATH=/usr/bin:/bin LC_ALL=C \"\$out/bin/wmm-sim\" sweep \"\$out/inputs/sweep.json\"" \
  "sweep-merge \"\${shards[@]}\" --out \"\$out/all\"" "#SBATCH --output=$w/dry/slurm/logs/shard-%a.%A.out"; do
  grep -qF -- "$want" "$w/dry.txt" || fail "--dry-run output lacks: $want"
done
# Each script is valid bash.
awk -v d="$w" '/^# ---- .*\.sbatch$/ { f = d "/" ++n ".sh"; next } /^# ---- / { f = "" } f { print > f }' "$w/dry.txt"
[[ -f $w/1.sh && -f $w/2.sh ]] || fail "--dry-run did not print two scripts"
bash -n "$w/1.sh" && bash -n "$w/2.sh" || fail "a generated script is not valid bash"

expect() {  # expect EXIT_STATUS MESSAGE ARGS...
  local want=$1 msg=$2; shift 2
  local rc=0
  ss "$@" > "$w/out.txt" 2>&1 || rc=$?
  [[ $rc -eq $want ]] || fail "sweep-slurm $*: exit $rc, want $want: $(cat "$w/out.txt")"
  grep -qF -- "$msg" "$w/out.txt" || fail "sweep-slurm $*: no '$msg' in: $(cat "$w/out.txt")"
}
expect 1 "--tasks must be at least 1 (is 0)" "$sweep" --out "$w/x" --tasks 0 --wmm-sim "$sim"
expect 1 "--tasks 201 is more than the sweep's 200 runs" "$sweep" --out "$w/x" --tasks 201 --wmm-sim "$sim"
sed 's/"wmm-sweep\/1"/"wmm-sweep\/9"/' "$sweep" > "$w/bad.json"
expect 1 "bad.json: /schema: must be \"wmm-sweep/1\"" "$w/bad.json" --out "$w/x" --tasks 2 --wmm-sim "$sim"
expect 1 "no-such-program: not a program" "$sweep" --out "$w/x" --tasks 2 --wmm-sim "$w/no-such-program"
[[ ! -e $w/x ]] || fail "a refused submission wrote $w/x"
mkdir -p "$w/full" && : > "$w/full/something"
expect 1 "exists and is not an empty folder" "$sweep" --out "$w/full" --tasks 2 --wmm-sim "$sim"
expect 1 "not a folder written by tools/sweep-slurm" --status "$w/full"
expect 2 "give one of SWEEP.json, --status DIR, --resume DIR"
expect 2 "SWEEP.json needs --out DIR and --tasks N" "$sweep" --tasks 2
echo "sweep-slurm --dry-run and bad input: as documented"
