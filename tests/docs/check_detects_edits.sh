#!/bin/sh
# tools/check-doc-figures must fail on a copy of docs/scenarios.md with one figure edited by hand
# (the realistic run's max |e1| after 15 s set to 0.999 mm) and another reworded away (the harsh
# run's "settled again from"): exit 1, FILE:LINE: quoted X, computed Y, and "figure not found".
# Usage: check_detects_edits.sh CHECK SOURCE_DIR WMM_SIM FIXED_TESTS TMP_DIR
set -eu
check=$1 src=$2 sim=$3 fixed=$4 tmp=$5
rm -rf "$tmp" && mkdir -p "$tmp/docs"
sed -E -e 's/(after 15 s \(measured )[0-9.]+/\10.999/' -e 's/settled again from/settling again from/' \
  "$src/docs/scenarios.md" > "$tmp/docs/scenarios.md"
if cmp -s "$src/docs/scenarios.md" "$tmp/docs/scenarios.md" || ! grep -q 'measured 0.999 /' "$tmp/docs/scenarios.md"; then
  echo "the edit did not apply: docs/scenarios.md was reworded; update this test"; exit 1
fi
status=0
"$check" --sim "$sim" --fixed-tests "$fixed" --docs-root "$tmp" --only docs/scenarios.md > "$tmp/out.txt" 2>&1 || status=$?
cat "$tmp/out.txt"
[ "$status" -eq 1 ] || { echo "expected exit status 1, got $status"; exit 1; }
grep -Eq '^docs/scenarios.md:[0-9]+: quoted 0.999, computed [0-9.]+ \(from wmm-sim run scenarios/paper-straight-realistic.json\)$' \
  "$tmp/out.txt" || { echo "no FILE:LINE: quoted 0.999, computed ... line"; exit 1; }
grep -q '^docs/scenarios.md: figure not found: ' "$tmp/out.txt" || { echo "no 'figure not found' line"; exit 1; }
echo "check-doc-figures detects: an edited figure, a figure not found"
