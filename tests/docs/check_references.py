#!/usr/bin/env python3
"""The repository is self-contained: no tracked file refers to a path outside it, and every
path the documents name exists.

  check_references.py ROOT              check the files `git ls-files` lists in ROOT (every file
                                        under ROOT, except .git, build and out, if ROOT is not
                                        the top of a git checkout)
  check_references.py --self-test DIR   write a scratch repository with known bad references
                                        into DIR and require that each is reported, by file:line

Checks:
  1. every text file, every line: no reference to the `shared` folder beside the checkout
     where the specification used to live (it is docs/control-law.md), no absolute path into
     the work, home or Users folder at a machine's file-system root, no relative path made of
     `../` steps that leaves ROOT (resolved from the file's folder);
  2. README.md and docs/**/*.md: every relative markdown link `[text](path)` resolves (from the
     file's folder) to a file or folder that exists, and so does every path they name that
     starts with one of the repository's top-level folders (`docs/...`, `tools/...`,
     `host_sim/...`: in backticks, code blocks or plain text; resolved from ROOT or from the
     file's folder; a `*` matches as in the shell, a path with `...` in it is left alone);
  3. every text file: every document name ending in `.md` that it names exists (with a folder:
     from ROOT or from the file's folder; a bare name: some tracked file has it), so that "see
     control-law.md" cannot point at a document the repository does not hold.

Prints one `FILE:LINE: problem` per finding. Exit status: 0 none, 1 findings, 2 usage error.
"""
import glob
import os
import re
import shutil
import subprocess
import sys

# Spelled so that this file does not match its own patterns.
OLD_SPEC = re.compile(r"\.\./shared\b|\bshared/desig[n]\b")
MACHINE_PATH = re.compile(r"(?<![\w.~$}-])/(?:wor[k]|hom[e]|User[s])(?=/|\b)")
UP_PATH = re.compile(r"(?:(?<=^)|(?<=[\s\"'`(<\[=,:]))((?:\.\./)+[\w./*-]*)")
MD_LINK = re.compile(r"!?\[[^\]]*\]\(\s*<?([^)\s>]+)>?(?:\s+\"[^\"]*\")?\s*\)")
MD_NAME = re.compile(r"(?<![\w./$}-])([\w-][\w./-]*\.md)\b")
SKIP_DIRS = {".git", "build", "out"}


def repo_files(root):
    try:
        top = subprocess.run(["git", "-C", root, "rev-parse", "--show-toplevel"], capture_output=True, check=True)
        if os.path.realpath(top.stdout.decode().strip()) != os.path.realpath(root):
            raise ValueError("ROOT is inside a checkout, not the top of one")
        r = subprocess.run(["git", "-C", root, "ls-files", "-z"], capture_output=True, check=True)
        return sorted(f for f in r.stdout.decode().split("\0") if f)
    except (OSError, ValueError, subprocess.CalledProcessError):
        files = []
        for d, dirs, names in os.walk(root):
            dirs[:] = [x for x in dirs if not (d == root and x in SKIP_DIRS)]
            files += [os.path.relpath(os.path.join(d, n), root) for n in names]
        return sorted(files)


def text_lines(path):
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError:
        return None  # listed by git but absent (deleted in the work tree)
    if b"\0" in data[:8192]:
        return None
    try:
        return data.decode("utf-8").splitlines()
    except UnicodeDecodeError:
        return None


def exists(root, rel):
    full = os.path.join(root, rel)
    if any(c in rel for c in "*?["):
        return bool(glob.glob(full))
    return os.path.exists(full)


def outside_problems(rel, line):
    if OLD_SPEC.search(line):
        return "names the specification's old place outside the repository (a shared folder beside the checkout); it is docs/control-law.md"
    m = MACHINE_PATH.search(line)
    if m:
        return f"absolute path '{m.group(0)}...' outside the repository"
    for m in UP_PATH.finditer(line):
        target = os.path.normpath(os.path.join(os.path.dirname(rel), m.group(1)))
        if target == ".." or target.startswith(".." + os.sep):
            return f"'{m.group(1)}' leaves the repository (from {os.path.dirname(rel) or '.'}/)"
    return None


def md_problems(root, rel, line, names):
    out = []
    for m in MD_NAME.finditer(line):
        path = m.group(1)
        if "/" in path:
            ok = exists(root, path) or exists(root, os.path.join(os.path.dirname(rel), path))
        else:
            ok = path in names
        if not ok:
            out.append(f"names '{path}', which the repository does not hold")
    return out


def doc_path_pattern(files):
    """`FOLDER/...` for each top-level folder of the repository (build and out are outputs)."""
    tops = sorted({f.split("/", 1)[0] for f in files if "/" in f} - SKIP_DIRS)
    return re.compile(r"(?<![\w./$}-])((?:" + "|".join(map(re.escape, tops)) + r")/[\w./*-]*)")


def doc_problems(root, rel, line, doc_path):
    out = []
    for m in MD_LINK.finditer(line):
        link = m.group(1)
        if re.match(r"[a-z][a-z0-9+.-]*:", link) or link.startswith("#"):
            continue  # a URL or an anchor on the same page
        path = link.split("#", 1)[0]
        target = os.path.normpath(os.path.join(os.path.dirname(rel), path))
        if target.startswith(".."):
            out.append(f"link '{link}' leaves the repository")
        elif not exists(root, target):
            out.append(f"link '{link}': no such file ({target})")
    for m in doc_path.finditer(line):
        path = m.group(1).rstrip(".,:;")
        if "..." in path or exists(root, path) or exists(root, os.path.join(os.path.dirname(rel), path)):
            continue
        out.append(f"'{path}': no such file or folder")
    return out


def check(root):
    problems = []
    files = repo_files(root)
    doc_path = doc_path_pattern(files)
    names = {os.path.basename(f) for f in files}
    for rel in files:
        lines = text_lines(os.path.join(root, rel))
        if lines is None:
            continue
        is_doc = rel == "README.md" or (rel.startswith("docs/") and rel.endswith(".md"))
        for n, line in enumerate(lines, 1):
            p = outside_problems(rel, line)
            if p:
                problems.append(f"{rel}:{n}: {p}")
            problems += [f"{rel}:{n}: {q}" for q in md_problems(root, rel, line, names)]
            if is_doc:
                problems += [f"{rel}:{n}: {q}" for q in doc_problems(root, rel, line, doc_path)]
    return files, problems


def self_test(work):
    """Known bad references in a scratch tree: each must be reported at its line, nothing else."""
    root = os.path.join(work, "repo")
    shutil.rmtree(root, ignore_errors=True)
    up, md = "../", ".md"  # spelled in pieces: this file is checked too
    spec = "shared" + "/design/control-law" + md
    tree = {
        "README.md": ["# scratch", "See `docs/control-law.md` and [the spec](docs/control-law.md#4b-law-pe).",
                      f"The law: `{up}{spec}`.", "Run `tools/nope --help`.", f"[old](docs/gone{md})"],
        "docs/control-law.md": ["# spec", "Back to [README](../README.md); `docs/*.md`; tools/run."],
        "tools/run": ["#!/bin/sh", "cd " + "/" + "work/main && make", f"cat {up}{up}elsewhere.txt",
                      f"cat {up}tools/run   # inside: fine"],
        "src/code.cpp": [f"// ({spec} section 4)", f'#include "{up}tools/run"',
                         f"// see control-law{md} §4 and notes{md}"],
        f"docs/more{md}": ["`src/code.cpp`, src/.../code.cpp and `src/missing.hpp`"],
    }
    for rel, lines in tree.items():
        os.makedirs(os.path.dirname(os.path.join(root, rel)), exist_ok=True)
        with open(os.path.join(root, rel), "w", encoding="utf-8") as f:
            f.write("\n".join(lines) + "\n")
    expected = ["README.md:3:", "README.md:4:", "README.md:5:", "tools/run:2:", "tools/run:3:", "src/code.cpp:1:",
                "src/code.cpp:3:",
                f"docs/more{md}:1:"]
    _, problems = check(root)
    for p in problems:
        print(p)
    got = [p.split(" ", 1)[0] for p in problems]
    missing = [e for e in expected if e not in got]
    extra = [g for g in got if g not in expected]
    if missing or extra:
        print(f"self-test FAILED: missing {missing}, unexpected {extra}")
        return 1
    print(f"self-test: all {len(expected)} bad references reported, nothing else")
    return 0


def main(argv):
    if len(argv) == 3 and argv[1] == "--self-test":
        return self_test(argv[2])
    if len(argv) != 2 or argv[1].startswith("-"):
        print(__doc__.split("\n\n")[1], file=sys.stderr)
        return 2
    root = argv[1]
    if not os.path.isdir(root):
        print(f"check_references: {root}: not a folder", file=sys.stderr)
        return 2
    files, problems = check(root)
    for p in problems:
        print(p)
    if problems:
        print(f"check_references: {len(problems)} problem(s) in {len(files)} files")
        return 1
    print(f"check_references: {len(files)} files, no path outside the repository, every document path exists")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
