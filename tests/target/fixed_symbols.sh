#!/usr/bin/env bash
# Checks that an ARM static library (the core) uses no floating point, heap, exceptions or
# RTTI: no reference to, or definition of, a forbidden runtime symbol, and no VFP instruction.
# Usage: fixed_symbols.sh [--allow-vfp] NM OBJDUMP LIBRARY|IMAGE
#        fixed_symbols.sh --expect-reject 'PATTERN|...' NM OBJDUMP LIBRARY
# --allow-vfp: for firmware images on the M4F, whose inner wheel loop may use the FPU; the core
# library is always checked without it.
# Exit: 0 clean, 1 forbidden symbols or instructions found (listed), 2 usage or tool error.
# --expect-reject proves the check can fail: it exits 0 only if the plain check on LIBRARY
# exits 1 and its report names every PATTERN.
set -uo pipefail
if [[ $# -eq 5 && $1 == --expect-reject ]]; then
  kinds=$2
  shift 2
  report=$(bash "$0" "$@")
  rc=$?
  echo "$report"
  if [[ $rc -ne 1 ]]; then
    echo "fixed_symbols: expected the check to reject $3 (exit 1), got exit $rc"
    exit 1
  fi
  IFS='|' read -ra patterns <<<"$kinds"
  for k in "${patterns[@]}"; do
    grep -q -- "$k" <<<"$report" || { echo "fixed_symbols: rejection did not name '$k'"; exit 1; }
  done
  echo "fixed_symbols: bad library rejected as expected (${kinds})"
  exit 0
fi
allow_vfp=0
if [[ $# -ge 1 && $1 == --allow-vfp ]]; then
  allow_vfp=1
  shift
fi
if [[ $# -ne 3 ]]; then
  echo "usage: $0 [--allow-vfp | --expect-reject 'PATTERN|...'] NM OBJDUMP LIBRARY" >&2
  exit 2
fi
nm_tool=$1 objdump_tool=$2 lib=$3
if [[ ! -f "$lib" ]]; then
  echo "fixed_symbols: $lib: no such library" >&2
  exit 2
fi
if ! symbols=$("$nm_tool" -A "$lib" 2>&1); then
  echo "fixed_symbols: $nm_tool failed on $lib: $symbols" >&2
  exit 2
fi
if [[ -z "$symbols" ]]; then
  echo "fixed_symbols: $lib has no symbols at all; refusing to call that clean" >&2
  exit 2
fi
echo "fixed_symbols: $(wc -l <<<"$symbols") symbol lines in $lib"

# Software floating point (__aeabi_d*/f*, int<->float conversions), libgcc float helpers,
# heap, operator new/delete, C++ ABI (exceptions, guards, RTTI), unwinder.
forbidden='(__aeabi_[df][a-z0-9]*|__aeabi_[ui]l?2[fd]|__aeabi_[fd]2[a-z0-9]*|__(add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|unord)[sdt]f[23]|__(fix|fixuns|float|floatun|extend|trunc)[a-z]*[sdt]f[a-z0-9]*|malloc|free|calloc|realloc|_Zn[wa][a-zA-Z0-9_]*|_Zd[la][a-zA-Z0-9_]*|__cxa_[a-z_]*|__gxx_personality[a-z0-9_]*|_Unwind_[A-Za-z_]*|_ZTI[a-zA-Z0-9_]*|_ZTS[a-zA-Z0-9_]*)'
found=$(awk '{print $NF}' <<<"$symbols" | grep -E "^${forbidden}\$" | sort -u)

if ! disassembly=$("$objdump_tool" -d "$lib" 2>&1); then
  echo "fixed_symbols: $objdump_tool failed on $lib" >&2
  exit 2
fi
# Every VFP/FPU instruction of ARMv7-M starts with "v" (vadd, vmov, vcvt, vldr, vpush, ...).
vfp=""
if [[ $allow_vfp -eq 0 ]]; then
  vfp=$(grep -E $'^ +[0-9a-f]+:\t[0-9a-f ]+\t+v[a-z]' <<<"$disassembly" | head -20)
fi

status=0
if [[ -n "$found" ]]; then
  echo "fixed_symbols: FORBIDDEN symbols in $lib:"
  sed 's/^/  /' <<<"$found"
  grep -E ":[^:]*[ ]+${forbidden}\$" <<<"$symbols" | sed 's/^/  where: /' | head -40
  status=1
fi
if [[ -n "$vfp" ]]; then
  echo "fixed_symbols: FORBIDDEN floating-point instructions in $lib (first 20):"
  sed 's/^/  /' <<<"$vfp"
  status=1
fi
if [[ $status -eq 0 ]]; then
  what="no float/double helpers, heap, new/delete, C++ ABI, unwinder"
  [[ $allow_vfp -eq 1 ]] && echo "fixed_symbols: clean ($what; VFP instructions allowed)" ||
    echo "fixed_symbols: clean ($what, VFP)"
fi
exit $status
