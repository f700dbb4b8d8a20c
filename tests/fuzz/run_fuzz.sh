#!/bin/sh
# Builds one libFuzzer target with clang (ASan + UBSan, leak detection on) and runs it on a copy of
# its seed corpus, for a bounded time or number of executions; prints the executions, seconds,
# findings and corpus size. Skips (exit 0, "SKIPPED") without clang or libFuzzer. A crash, leak,
# timeout (an input taking more than --timeout s) or sanitizer report fails (exit 1) and keeps the
# input under OUTDIR/NAME.artifacts/, its path printed.  Used by the CTests fuzz.* and tools/fuzz.
# Usage: run_fuzz.sh [--runs N] [--timeout S] [--opt -O1|-O2] [--max-len BYTES] NAME SECONDS OUTDIR SEEDS INCLUDES -- SOURCES...
#   SECONDS bounds the time (0: no bound, with --runs); --runs N stops after N executions.
set -eu
runs=""; timeout=10; opt=-O1; max_len=4096
while :; do
  case "$1" in
    --runs) runs=$2; shift 2 ;;
    --timeout) timeout=$2; shift 2 ;;
    --opt) opt=$2; shift 2 ;;
    --max-len) max_len=$2; shift 2 ;;
    *) break ;;
  esac
done
name=$1; seconds=$2; out=$3; seeds=$4; includes=$5; shift 5
[ "$1" = "--" ] && shift
clang=$(command -v clang++ || command -v clang++-14 || true)
if [ -z "$clang" ]; then echo "fuzz $name: SKIPPED: clang++ not installed (apt-get install clang libclang-rt-14-dev)"; exit 0; fi
mkdir -p "$out"
inc=""
for d in $(echo "$includes" | tr ';' ' '); do inc="$inc -I$d"; done
# shellcheck disable=SC2086  # $inc is a list of -I flags
if ! "$clang" -std=c++20 "$opt" -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined $inc "$@" -o "$out/$name" 2> "$out/$name.build.log"; then
  if grep -q "fuzzer" "$out/$name.build.log" && grep -qi "cannot find\|no such file" "$out/$name.build.log"; then
    echo "fuzz $name: SKIPPED: libFuzzer runtime missing (apt-get install libclang-rt-14-dev)"; exit 0
  fi
  cat "$out/$name.build.log"; exit 1
fi
rm -rf "$out/$name.corpus"; mkdir -p "$out/$name.corpus" "$out/$name.artifacts"
cp "$seeds"/* "$out/$name.corpus/"
limit="-max_total_time=$seconds"
[ -n "$runs" ] && limit="$limit -runs=$runs"
start=$(date +%s)
status=0
# shellcheck disable=SC2086  # $limit is one or two flags
ASAN_OPTIONS=detect_leaks=1 "$out/$name" $limit -timeout="$timeout" -detect_leaks=1 -print_final_stats=1 \
  -rss_limit_mb=1024 -max_len="$max_len" -artifact_prefix="$out/$name.artifacts/" "$out/$name.corpus" \
  > "$out/$name.log" 2>&1 || status=$?
took=$(( $(date +%s) - start ))
execs=$(grep "stat::number_of_executed_units" "$out/$name.log" | awk '{print $2}')
rss=$(grep "stat::peak_rss_mb" "$out/$name.log" | awk '{print $2}')
corpus=$(ls "$out/$name.corpus" | wc -l)
found=$(ls "$out/$name.artifacts" | wc -l)
if [ "$status" -ne 0 ] || [ "$found" -ne 0 ]; then
  tail -40 "$out/$name.log"
  echo "fuzz $name: FAILED after ${execs:-?} executions in $took s: findings=$found (exit $status); log $out/$name.log"
  for f in "$out/$name.artifacts"/*; do [ -e "$f" ] && echo "fuzz $name: input kept: $f (rerun: $out/$name $f)"; done
  exit 1
fi
echo "fuzz $name: $execs executions in $took s, crashes=0 leaks=0 timeouts=0 (peak rss ${rss} MB, corpus $corpus inputs)"
