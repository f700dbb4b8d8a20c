#!/usr/bin/env bash
# A one-hour weld (scenarios/long/weld-1h.json: 360,000 ticks of 10 ms on a 30 m seam, wheel law
# pe) in SIL and in PIL (wmm_qemu under QEMU, semihosting): every tick's outputs identical, the
# wire sequence numbers (both directions) wrapping five times without a link error, the firmware's
# stack watermark after one hour that of the first minute, and in the SIL trace no saturated or
# singular tick and every estimate inside the envelope's bounds at every tick.
# usage: long_weld.sh PIL_COMPARE SIM IMAGE SCENARIO DIR
set -euo pipefail
PIL=$1 SIM=$2 IMAGE=$3 SCEN=$4 DIR=$5
for f in "$PIL" "$SIM"; do
  [ -x "$f" ] || { echo "long_weld: $f not found; build the host preset first"; exit 1; }
done
rm -rf "$DIR"
mkdir -p "$DIR"
fail() { echo "FAIL: $*"; exit 1; }

"$PIL" "$SCEN" --firmware "$IMAGE" --duration 60 > "$DIR/minute.txt" 2> /dev/null || fail "PIL, first minute: $(cat "$DIR/minute.txt")"
"$PIL" "$SCEN" --firmware "$IMAGE" > "$DIR/hour.txt" 2> /dev/null || fail "PIL, one hour: $(cat "$DIR/hour.txt")"
cat "$DIR/hour.txt"
grep -q "360001 ticks: SIL and PIL identical (0 differing)" "$DIR/hour.txt" || fail "SIL and PIL differ over the hour"
grep -q "link errors 0, uart overruns 0" "$DIR/hour.txt" || fail "link errors over the hour"
stack() { sed -n 's/.*firmware stack used \([0-9]*\) B.*/\1/p' "$1"; }
s1=$(stack "$DIR/minute.txt") s60=$(stack "$DIR/hour.txt")
[ -n "$s1" ] && [ "$s1" = "$s60" ] || fail "stack watermark after one minute ${s1:-?} B, after one hour ${s60:-?} B"

"$SIM" run "$SCEN" --out "$DIR/sil" --quiet
/usr/bin/python3 - "$DIR/sil" <<'PY'
import csv, json, sys
d = sys.argv[1]
s = json.load(open(d + "/summary.json"))
bad = {k: v for k, v in s.get("flag_ticks", {}).items() if k not in ("pe_skipped",)}
if bad:
    sys.exit(f"FAIL: flagged ticks over the hour: {bad}")
# The envelope's bounds (control_core/include/wmm/core/envelope.hpp): L in [0.15, 0.26] m,
# 1/r in [25, 50] 1/m, b/r in [2, 6].
lo = {"L": 1e9, "a1": 1e9, "a2": 1e9}
hi = {"L": -1e9, "a1": -1e9, "a2": -1e9}
n = 0
with open(d + "/trace.csv") as f:
    for row in csv.DictReader(f):
        n += 1
        for k in ("L1_hat", "L2_hat", "L3_hat"):
            v = float(row[k]); lo["L"] = min(lo["L"], v); hi["L"] = max(hi["L"], v)
        r, b = float(row["r_hat"]), float(row["b_hat"])
        for k, v in (("a1", 1 / r), ("a2", b / r)):
            lo[k] = min(lo[k], v); hi[k] = max(hi[k], v)
ok = 0.15 <= lo["L"] and hi["L"] <= 0.26 and 25 <= lo["a1"] and hi["a1"] <= 50 and 2 <= lo["a2"] and hi["a2"] <= 6
print(f"SIL trace, {n} rows: L_hat in [{lo['L']:.6f}, {hi['L']:.6f}] m, 1/r_hat in [{lo['a1']:.4f}, {hi['a1']:.4f}] 1/m, "
      f"b_hat/r_hat in [{lo['a2']:.4f}, {hi['a2']:.4f}]; flagged ticks: {s.get('flag_ticks', {})}; "
      f"settled from {s['settling_time_s']} s, final |e1| {abs(s['errors']['e1']['final']) * 1e3:.6f} mm")
if not ok:
    sys.exit("FAIL: an estimate left the envelope's bounds")
PY
rm -f "$DIR/sil/trace.csv"  # 210 MB
echo "long weld: 360001 ticks, SIL and PIL identical, no link error, stack ${s60} B after 1 min and after 1 h"
