#!/bin/sh
# Runs a bench image under QEMU with its whole output in FILE (the per-tick "o ..." lines are
# tools/bench's input) and prints the rest: the figures, any error, and where the ticks went.
# Usage: qemu_to_file.sh FILE QEMU_COMMAND...
out=$1
shift
"$@" >"$out" 2>&1
rc=$?
grep -v '^o ' "$out"
echo "per-tick output: $out ($(grep -c '^o ' "$out") lines)"
exit $rc
