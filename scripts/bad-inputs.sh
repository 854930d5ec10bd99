#!/usr/bin/env bash
# Runs the bad inputs of tests/cli/data/bad-inputs.txt through the dustcake CLI and prints how each ended, as the
# Markdown table of docs/cli.md ("Bad inputs tried"): command, exit status, the first line of the message.
# Usage: scripts/bad-inputs.sh [--check] [DUSTCAKE]   (default build/bin/dustcake)
#   --check: exit 1 if any input was accepted (status 0), crashed (a signal, status >= 128) or ended as an internal
#            error (3); the CTest cli.usage.bad_inputs_tally runs it so.
set -uo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
check=0
if [ "${1:-}" = "--check" ]; then check=1; shift; fi
D=$(realpath "${1:-$here/build/bin/dustcake}")
list=$here/tests/cli/data/bad-inputs.txt
W=$(mktemp -d "${TMPDIR:-/tmp}/dustcake-bad-inputs.XXXXXX")
trap 'rm -rf "$W"' EXIT
cd "$W" || exit 1
"$D" aggregate build bpca --grains 40 --seed 3 -q -o cake.h5 >/dev/null || exit 1
"$D" table demo -o T.h5 --csv T.csv >/dev/null || exit 1
ln -s cake.h5 link.h5
printf 'x,y\n1,2\n2,4\n' > in.csv
printf 'x,y\n1,2\n2\n3,8\n' > ragged.csv
printf 'x,y\n0,2\n1,4\n' > zero.csv
printf 'name = 5\nsurface_energy = "25 mJ/m^2"\nyoungs_modulus = "54 GPa"\npoisson_ratio = 0.17\ndensity = "2650 kg/m^3"\nxi_crit = "2 nm"\n' > name5.toml
mkdir -p scratch
bad=0
echo "| command (after \`dustcake\`) | exit | message (first line) |"
echo "|---|---|---|"
while IFS= read -r line; do
  case "$line" in ''|'#'*) continue ;; esac
  shown=$line
  cmd=${line//\$C/cake.h5}; cmd=${cmd//\$L/link.h5}; cmd=${cmd//\$T/T.h5}; cmd=${cmd//\$V/T.csv}
  cmd=${cmd//\$P/in.csv}; cmd=${cmd//\$R/ragged.csv}; cmd=${cmd//\$Z/zero.csv}; cmd=${cmd//\$N/name5.toml}
  cmd=${cmd//\$W/scratch}
  # Words split on blanks; no quoting is needed by the list (a literal '"' stays in its word).
  read -r -a args <<< "$cmd"
  for k in "${!args[@]}"; do [ "${args[$k]}" = '$E' ] && args[$k]=""; done   # $E: an empty argument
  before=$(sha256sum cake.h5 T.h5 in.csv | sha256sum)
  out=$(timeout 60 "$D" "${args[@]}" 2>&1 </dev/null)
  rc=$?
  after=$(sha256sum cake.h5 T.h5 in.csv | sha256sum)
  msg=$(grep -m1 -E 'error|Error|required|not expected|did you mean' <<< "$out" || head -1 <<< "$out")
  msg=${msg//|/\\|}
  note=""
  [ "$before" != "$after" ] && note=" **(an input changed)**"
  if [ $rc -eq 0 ] || [ $rc -eq 3 ] || [ $rc -ge 124 ] || [ -n "$note" ]; then bad=$((bad + 1)); note="$note **(not refused cleanly)**"; fi
  echo "| \`${shown//|/\\|}\` | $rc | ${msg}${note} |"
  rm -rf scratch/*
done < "$list"
echo
echo "$(grep -cvE '^(#|$)' "$list") inputs; $bad not refused cleanly (exit 0, 3, a signal or a timeout, or an input changed)."
[ $check -eq 1 ] && [ $bad -gt 0 ] && exit 1
exit 0
