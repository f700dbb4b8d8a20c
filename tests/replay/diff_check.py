#!/usr/bin/python3
"""Checks `wmm-replay diff A B` against the simulator's own figures: the two runs' summary.json
(written by the runner, not by the diff code) and the one gain the scenarios differ in.

  diff_check.py WMM_REPLAY A.wmmlog A/summary.json B.wmmlog B/summary.json OUT_DIR KEY NAME VALUE_A VALUE_B

Prints every check that failed and exits 1 if any did, else prints "diff-check: ok".
"""
import json
import math
import os
import re
import subprocess
import sys


def main():
    replay, log_a, sum_a, log_b, sum_b, out, key, name, va, vb = sys.argv[1:11]
    va, vb = float(va), float(vb)
    failed = []

    def check(ok, what):
        if not ok:
            failed.append(what)

    jpath = os.path.join(out, "diff.json")
    if os.path.exists(jpath):
        os.remove(jpath)
    p = subprocess.run([replay, "diff", log_a, log_b, "--json", jpath], capture_output=True, text=True)
    print(p.stdout, p.stderr, sep="")
    check(p.returncode == 0, "exit status %d, expected 0" % p.returncode)
    text = p.stdout
    with open(jpath) as f:
        d = json.load(f)
    with open(sum_a) as f:
        sa = json.load(f)
    with open(sum_b) as f:
        sb = json.load(f)

    # (1) Exactly the changed key, with both values, in the text and the JSON.
    m = re.search(r"configuration: (\d+) of \d+ keys differ", text)
    check(m is not None and m.group(1) == "1", "text does not say exactly 1 key differs")
    lines = [ln for ln in text.splitlines() if ln.startswith("  %s (%s" % (name, key))]
    check(len(lines) == 1, "no single line for %s (%s)" % (name, key))
    if lines:
        nums = [float(x) for x in lines[0].split(")", 1)[1].split()]
        check(len(nums) == 3 and math.isclose(nums[0], va, rel_tol=1e-6) and math.isclose(nums[1], vb, rel_tol=1e-6)
              and math.isclose(nums[2], vb - va, rel_tol=1e-5), "line %r: not A %g, B %g, B-A" % (lines[0], va, vb))
    check("configurations identical" not in text, "says identical")
    cfg = d["configuration_differs"]
    check([c["key"] for c in cfg] == [key], "JSON differing keys %s, expected [%s]" % ([c["key"] for c in cfg], key))
    if cfg:
        check(math.isclose(cfg[0]["a"], va, rel_tol=1e-6) and math.isclose(cfg[0]["b"], vb, rel_tol=1e-6),
              "JSON values %s, %s" % (cfg[0]["a"], cfg[0]["b"]))

    # (2) The figures against each run's summary.json.
    for side, s in (("a", sa), ("b", sb)):
        f = d[side]
        check(f["ticks"] == s["ticks"] + 1, "%s: %d records, summary has ticks 0..%d" % (side, f["ticks"], s["ticks"]))
        check(sum(f["state_ticks"].values()) == f["ticks"], "%s: state ticks %s do not sum to %d" % (side, f["state_ticks"], f["ticks"]))
        check(f["duration_s"] == s["duration_s"], "%s: duration %r, summary %r" % (side, f["duration_s"], s["duration_s"]))
        check(f["settling_time_s"] == s["settling_time_s"],
              "%s: settling %r, summary %r" % (side, f["settling_time_s"], s["settling_time_s"]))
        # The log holds the controller's inputs: the true errors rounded to their words (SeamError
        # Q33, Angle Q28), so within half an LSB of the summary's.
        for e, half_lsb in (("e1", 2.0**-34), ("e2", 2.0**-34), ("e3", 2.0**-29)):
            for fig in ("max_abs", "final"):
                check(abs(f["errors"][e][fig] - s["errors"][e][fig]) <= half_lsb * 1.001,
                      "%s: %s %s %r, summary %r" % (side, fig, e, f["errors"][e][fig], s["errors"][e][fig]))
        check(f["estimates"]["L_hat"] == s["estimates"]["L_hat"], "%s: L_hat %s, summary %s" % (side, f["estimates"]["L_hat"], s["estimates"]["L_hat"]))
        check(f["estimates"]["r_hat"] == s["estimates"]["r_hat"], "%s: r_hat" % side)
        check(f["estimates"]["b_hat"] == s["estimates"]["b_hat"], "%s: b_hat" % side)
    check(sa["settling_time_s"] != sb["settling_time_s"] or sa["errors"]["e1"]["max_abs"] != sb["errors"]["e1"]["max_abs"],
          "the two runs do not differ at all (the test would prove nothing)")
    # The text shows the same settling times as the summaries (printed %g).
    m = re.search(r"settling time \[s\]\s+(not settled|\S+)\s+(not settled|\S+)", text)
    check(m is not None and all(
        (x == "not settled") if s["settling_time_s"] is None else math.isclose(float(x), s["settling_time_s"], rel_tol=1e-5)
        for x, s in zip(m.groups(), (sa, sb))), "text settling row %r" % (m.group(0) if m else None))

    for f in failed:
        print("FAIL:", f)
    if failed:
        sys.exit(1)
    print("diff-check: ok")


if __name__ == "__main__":
    main()
