#!/bin/sh
# Builds one libFuzzer target with clang (ASan + UBSan) and runs it for a bounded time on a copy
# of its seed corpus; prints the number of executions. Skips (exit 0, "SKIPPED") without clang
# or libFuzzer.  Usage: run_fuzz.sh NAME SECONDS OUTDIR SEEDS INCLUDES -- SOURCES...
set -eu
name=$1; seconds=$2; out=$3; seeds=$4; includes=$5; shift 5
[ "$1" = "--" ] && shift
clang=$(command -v clang++ || command -v clang++-14 || true)
if [ -z "$clang" ]; then echo "fuzz $name: SKIPPED: clang++ not installed (apt-get install clang libclang-rt-14-dev)"; exit 0; fi
mkdir -p "$out"
inc=""
for d in $(echo "$includes" | tr ';' ' '); do inc="$inc -I$d"; done
if ! "$clang" -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined $inc "$@" -o "$out/$name" 2> "$out/$name.build.log"; then
  if grep -q "fuzzer" "$out/$name.build.log" && grep -qi "cannot find\|no such file" "$out/$name.build.log"; then
    echo "fuzz $name: SKIPPED: libFuzzer runtime missing (apt-get install libclang-rt-14-dev)"; exit 0
  fi
  cat "$out/$name.build.log"; exit 1
fi
rm -rf "$out/$name.corpus"; mkdir -p "$out/$name.corpus"
cp "$seeds"/* "$out/$name.corpus/"
"$out/$name" -max_total_time="$seconds" -print_final_stats=1 -rss_limit_mb=1024 -max_len=4096 "$out/$name.corpus" > "$out/$name.log" 2>&1 || { tail -40 "$out/$name.log"; exit 1; }
execs=$(grep "stat::number_of_executed_units" "$out/$name.log" | awk '{print $2}')
cov=$(grep "stat::peak_rss_mb" "$out/$name.log" | awk '{print $2}')
echo "fuzz $name: $execs executions in ${seconds} s, no crash (peak rss ${cov} MB, corpus $(ls "$out/$name.corpus" | wc -l) inputs)"
