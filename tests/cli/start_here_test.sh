#!/usr/bin/env bash
# Runs the walkthrough of docs/start-here.md as a new user would: every command of its `sh`
# blocks, in order, in an empty directory, with the built safevln first on the PATH. Setup
# lines (scripts/..., export PATH) are what the build already did. Then checks that every
# file the page's output table names exists in the runs it made, and that the picture exists.
set -u
BIN=$1
REPO=$(cd "$(dirname "$0")/../.." && pwd)
DOC=$REPO/docs/start-here.md
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1
PATH=$(dirname "$BIN"):$PATH
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }

# The commands of the ```sh blocks, one per line.
awk '/^```sh$/ {run = 1; next} /^```/ {run = 0} run && NF' "$DOC" >commands.txt
grep -q '^safevln eval' commands.txt || { echo "FAIL: no eval command in $DOC"; exit 1; }
n=0
while IFS= read -r cmd; do
  case $cmd in scripts/* | "export PATH"*) continue ;; esac
  n=$((n + 1))
  if bash -c "$cmd" >"out_$n.log" 2>&1; then
    ok "$cmd"
  else
    bad "$cmd"
    tail -5 "out_$n.log"
  fi
done <commands.txt

# The output files the page's table lists (rows "| `name` | ...").
files=$(sed -n 's/^| `\([a-z_]*\.[a-z]*\)` |.*/\1/p' "$DOC")
[ -n "$files" ] || bad "no output-file table in $DOC"
for run in out/eval/first_off out/eval/first_full; do
  for f in $files; do
    [ -s "$run/$f" ] || bad "$run/$f named by the page but not written"
  done
done
ls out/viz/episode/*.png >/dev/null 2>&1 && ok "viz episode picture written" ||
  bad "no picture under out/viz/episode/"
exit $fail
