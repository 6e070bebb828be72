# shellcheck shell=bash disable=SC2034
# Shared by the script tests that count their checks (sourced, bash): a
# scratch folder $tmp, removed on exit, and check.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0
# check NAME COMMAND...: runs COMMAND, prints "ok: NAME" or "FAILED: NAME"
# and counts it in $pass or $fail.
check () {
  local name=$1; shift
  if "$@"; then pass=$((pass + 1)); echo "ok: $name"
  else fail=$((fail + 1)); echo "FAILED: $name"; fi
}
