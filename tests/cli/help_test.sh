#!/usr/bin/env bash
# Every subcommand's --help, walked from the root: each option has a description, no option
# shows CLI11's "{false}" / "{}" / "=[]" noise, and every seed defaults to 1.
set -u
BIN=$1
fail=0
checked=0

# help_of <subcommand words...>: prints the help text (exit code 0 required).
help_of() {
  # shellcheck disable=SC2068
  if ! "$BIN" $@ --help 2>&1; then echo "FAIL: safevln $* --help exited non-zero" >&2; return 1; fi
}

# walk <subcommand words...>
walk() {
  local text
  text=$(help_of "$@") || { fail=1; return; }
  checked=$((checked + 1))
  # CLI11 pads an option's names and type to 30 columns and starts its description there, or
  # on the next line (30 spaces in) when they are longer. An option line whose column 31 is
  # blank, without such a continuation line, has no description.
  local undocumented
  undocumented=$(printf '%s\n' "$text" | awk '
    function trim(t) { sub(/ +$/, "", t); return t }
    /^[A-Za-z]+:/ { if (pending != "") print pending; pending = ""; in_opts = /^Options:/; next }
    in_opts && /^  -/ {
      if (pending != "") print pending
      line = trim($0)
      documented = length(line) > 30 && substr(line, 30, 1) == " " && substr(line, 31, 1) != " "
      pending = documented ? "" : line
      next
    }
    in_opts && index($0, "                              ") == 1 && substr($0, 31, 1) != " " { pending = ""; next }
    END { if (pending != "") print pending }')
  if [ -n "$undocumented" ]; then
    echo "FAIL: safevln $* --help: undocumented: $undocumented"; fail=1
  fi
  if printf '%s\n' "$text" | grep -E -- '\{false\}|\{true\}|\{\}|=\[\]|=""' >/dev/null; then
    echo "FAIL: safevln $* --help shows default noise:"
    printf '%s\n' "$text" | grep -E -- '\{false\}|\{true\}|\{\}|=\[\]|=""'; fail=1
  fi
  local seed
  seed=$(printf '%s\n' "$text" | grep -E -- '^  --seed ' || true)
  if [ -n "$seed" ] && ! printf '%s\n' "$seed" | grep -qE -- '=1( |$)'; then
    echo "FAIL: safevln $* --seed default is not 1: $seed"; fail=1
  fi
  local subs
  subs=$(printf '%s\n' "$text" | awk '/^Subcommands:/ { s = 1; next } s && /^  [a-z]/ { print $1 }')
  for s in $subs; do walk "$@" "$s"; done
}

walk
[ "$checked" -ge 20 ] || { echo "FAIL: only $checked commands walked"; fail=1; }
echo "checked the --help of $checked commands"
exit $fail
