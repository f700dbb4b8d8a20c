#!/usr/bin/python3
"""Size report of a firmware image: flash, static RAM, and worst-case stack from the
-fstack-usage / -fcallgraph-info data of the image's own sources (the call tree from main and
from each interrupt handler; calls into libraries without such data are listed as unknown)."""
import argparse
import glob
import os
import re
import subprocess
import sys


def sections(size_tool, elf):
    out = subprocess.run([size_tool, "-A", "-d", elf], check=True, capture_output=True, text=True).stdout
    sec = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 3 and parts[0].startswith("."):
            sec[parts[0]] = int(parts[1])
    return sec


def parse_callgraphs(su_dirs):
    """Nodes (name -> own stack bytes, qualifier) and edges from GCC's .ci (VCG) files."""
    frames, edges = {}, {}
    files = [f for d in su_dirs for f in glob.glob(os.path.join(d, "**", "*.ci"), recursive=True)]
    for ci in files:
        text = open(ci, encoding="utf-8", errors="replace").read()
        for m in re.finditer(r'node:\s*\{\s*title:\s*"([^"]+)"\s*label:\s*"([^"]*)"', text):
            title, label = m.group(1), m.group(2)
            s = re.search(r"(\d+) bytes \((static|dynamic|dynamic,bounded)\)", label)
            if s:
                frames[title] = (int(s.group(1)), s.group(2))
            elif frames.get(title) is None:
                frames[title] = None
        for m in re.finditer(r'edge:\s*\{\s*sourcename:\s*"([^"]+)"\s*targetname:\s*"([^"]+)"', text):
            edges.setdefault(m.group(1), set()).add(m.group(2))
    return frames, edges


def worst(root, frames, edges, unknown, stack=()):
    if root in stack:
        unknown.add(root + " (recursion)")
        return 0
    f = frames.get(root)
    if f is None and ("C1E" in root or "D1E" in root):
        # Complete-object constructors/destructors are aliases of the base-object ones.
        f = frames.get(root.replace("C1E", "C2E").replace("D1E", "D2E"))
    if f is None and ":" in root:
        f = frames.get(root.rsplit(":", 1)[1])
    own = 0
    if f is None:
        unknown.add(root)
    else:
        own = f[0]
        if f[1] != "static":
            unknown.add(root + " (" + f[1] + ")")
    deepest = 0
    for callee in edges.get(root, ()):
        deepest = max(deepest, worst(callee, frames, edges, unknown, stack + (root,)))
    return own + deepest


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--elf", required=True)
    ap.add_argument("--size", required=True)
    ap.add_argument("--nm", required=True)
    ap.add_argument("--su-dir", action="append", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--max-stack", type=int, default=0,
                    help="fail (exit 1) if the worst stack exceeds this many bytes (the linker script's reserve)")
    a = ap.parse_args()

    sec = sections(a.size, a.elf)
    flash = sum(sec.get(s, 0) for s in (".isr_vector", ".text", ".ARM.exidx", ".data"))
    ram = sec.get(".data", 0) + sec.get(".bss", 0)
    frames, edges = parse_callgraphs(a.su_dir)
    # Reset_Handler runs main on the main stack; every other handler may interrupt it there.
    roots = [n for n in frames if n == "Reset_Handler" or n.endswith("_Handler") or n.endswith("_IRQHandler")]
    if "Reset_Handler" not in frames:
        sys.exit("size_report: no call graph for Reset_Handler (was the runtime built with -fcallgraph-info?)")
    lines = [f"image {os.path.basename(a.elf)}",
             f"flash {flash} bytes (.isr_vector + .text + .ARM.exidx + .data)",
             f"static RAM {ram} bytes (.data {sec.get('.data', 0)} + .bss {sec.get('.bss', 0)})"]
    isr_worst = 0
    main_worst = 0
    for r in sorted(roots):
        unknown = set()
        w = worst(r, frames, edges, unknown)
        if r == "Reset_Handler":
            main_worst = w
        else:
            isr_worst = max(isr_worst, w)
        note = f"; lower bound, unknown: {', '.join(sorted(unknown))}" if unknown else ""
        lines.append(f"stack from {r}: {w} bytes{note}")
    # An interrupt stacks 8 words (26 with the FPU context) on top of the deepest main path.
    lines.append(f"worst stack (static analysis): {main_worst + isr_worst + 104} bytes "
                 f"(reset/main path {main_worst} + deepest interrupt handler {isr_worst} + 104 exception frame with FPU context)")
    text = "\n".join(lines) + "\n"
    with open(a.out, "w", encoding="utf-8") as f:
        f.write(text)
    sys.stdout.write(text)
    total = main_worst + isr_worst + 104
    if a.max_stack and total > a.max_stack:
        sys.stderr.write(f"size_report: {a.elf}: worst stack {total} bytes exceeds the reserve of {a.max_stack} bytes\n")
        sys.exit(1)


if __name__ == "__main__":
    main()
