# Option parsing shared by the shell tools (sourced, not run).
# value_of TOOL OPTION [VALUE ...]: prints the value that follows OPTION, or says that OPTION needs
# one and exits 2 (a usage error, like an unknown option). Call it as: x=$(value_of demo "$@").
value_of() {
  if [[ $# -lt 3 || $3 == --* ]]; then
    echo "$1: $2 needs a value (see --help)" >&2
    exit 2
  fi
  printf '%s' "$3"
}
