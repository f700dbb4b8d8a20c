#!/usr/bin/env bash
# Runs one command and checks what a user would see: its exit status, what it printed, and the
# files it must not have left. Prints the command's output, then every check that failed.
# Usage: expect.sh [--rc N] [--has REGEX]... [--lacks REGEX]... [--stderr-empty]
#                  [--no-path PATH]... [--file-has FILE REGEX]... [--file-lacks FILE REGEX]... -- COMMAND [ARG...]
#   --has/--lacks: extended regex on stdout and stderr together; --no-path: PATH must not exist
#   after the command (removed before it runs); --file-has/--file-lacks: FILE must exist and
#   match / not match REGEX.
set -uo pipefail
rc_want=0
has=() lacks=() no_path=() file_has=() file_lacks=()
stderr_empty=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --rc) rc_want=$2; shift 2 ;;
    --has) has+=("$2"); shift 2 ;;
    --lacks) lacks+=("$2"); shift 2 ;;
    --no-path) no_path+=("$2"); shift 2 ;;
    --file-has) file_has+=("$2" "$3"); shift 3 ;;
    --file-lacks) file_lacks+=("$2" "$3"); shift 3 ;;
    --stderr-empty) stderr_empty=1; shift ;;
    --) shift; break ;;
    *) echo "expect.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[[ $# -gt 0 ]] || { echo "expect.sh: no command" >&2; exit 2; }
for p in "${no_path[@]}"; do rm -rf -- "$p"; done
out=$(mktemp) err=$(mktemp)
trap 'rm -f "$out" "$err"' EXIT
"$@" >"$out" 2>"$err" </dev/null
rc=$?
echo "--- command: $*"
echo "--- stdout:"; cat "$out"
echo "--- stderr:"; cat "$err"
echo "--- exit status $rc"
failed=0
fail() { echo "FAIL: $*"; failed=1; }
[[ $rc -eq $rc_want ]] || fail "exit status $rc, expected $rc_want"
for r in "${has[@]}"; do cat "$out" "$err" | grep -Eq -- "$r" || fail "output lacks /$r/"; done
for r in "${lacks[@]}"; do ! cat "$out" "$err" | grep -Eq -- "$r" || fail "output has /$r/"; done
[[ $stderr_empty -eq 0 || ! -s $err ]] || fail "stderr is not empty"
for p in "${no_path[@]}"; do [[ ! -e $p ]] || fail "$p exists"; done
for ((i = 0; i < ${#file_has[@]}; i += 2)); do
  f=${file_has[i]} r=${file_has[i + 1]}
  if [[ ! -f $f ]]; then fail "$f missing"; elif ! grep -Eq -- "$r" "$f"; then fail "$f lacks /$r/"; fi
done
for ((i = 0; i < ${#file_lacks[@]}; i += 2)); do
  f=${file_lacks[i]} r=${file_lacks[i + 1]}
  if [[ ! -f $f ]]; then fail "$f missing"; elif grep -Eq -- "$r" "$f"; then fail "$f has /$r/: $(grep -Em1 -- "$r" "$f")"; fi
done
[[ $failed -eq 0 ]] && echo "expect: ok"
exit $failed
