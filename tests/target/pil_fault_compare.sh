#!/bin/sh
# A fault run with the firmware image under QEMU (--pil) and with its lockstep node in-process
# (-c sitl) must agree: the same trace.csv byte for byte (set-points, states, flags) and the same
# supervisor events in summary.json.  Usage: pil_fault_compare.sh WMM_SIM FIRMWARE OUTDIR SCENARIO [--faults FILE]
set -eu
sim=$1; fw=$2; out=$3; scenario=$4; shift 4
rm -rf "$out"; mkdir -p "$out"
"$sim" run "$scenario" "$@" --out "$out/sitl" -c sitl -q
"$sim" run "$scenario" "$@" --out "$out/pil" --pil --firmware "$fw" -q
cmp "$out/sitl/trace.csv" "$out/pil/trace.csv" || { echo "SITL and PIL traces DIFFER"; exit 1; }
python3 - "$out/sitl/summary.json" "$out/pil/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p))["supervisor"] for p in sys.argv[1:3])
if a != b:
    print("SITL and PIL supervisor events DIFFER:\n", a, "\n", b); sys.exit(1)
print("SITL and PIL identical: final state", a["final_state"], "after", len(a["events"]), "events:",
      "; ".join("tick %d %s" % (e["tick"], e["event"]) for e in a["events"]))
PY
