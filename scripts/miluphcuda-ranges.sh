#!/usr/bin/env bash
# Which miluphcuda snippet each table gives, per phi range (docs/validation.md "The miluphcuda snippet on the shipped
# tables"): one line per table and range with what `table miluphcuda` (auto) writes and both candidates' figures
# (from --miluphcuda-model sirono|palpha --force --json: the same fits, forced only to print a refused one's figures).
# Usage: scripts/miluphcuda-ranges.sh [MATERIAL ...]   (default: silica-pd08 ice-wada silica-lab, from tables/)
set -euo pipefail
cd "$(dirname "$0")/.."
D=${DUSTCAKE:-build/bin/dustcake}
[ $# -gt 0 ] || set -- silica-pd08 ice-wada silica-lab
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for t in "$@"; do
  for r in full 0.15:0.25 0.2:0.3 0.25:0.35 0.3:0.4 0.35:0.45 0.4:0.5 0.45:0.55 0.5:0.6 0.2:0.4 0.3:0.5; do
    args=()
    [ "$r" = full ] || args=(--miluphcuda-phi-range "$r")
    if "$D" table miluphcuda "tables/$t/table.h5" "${args[@]}" -o "$tmp/a.cfg" --json > "$tmp/a.json" 2> /dev/null; then
      auto=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['model'])" "$tmp/a.json")
    else
      auto=refused
    fi
    for m in sirono palpha; do
      "$D" table miluphcuda "tables/$t/table.h5" "${args[@]}" --miluphcuda-model $m --force -o "$tmp/$m.cfg" --json \
        > "$tmp/$m.json" 2> /dev/null || echo '{}' > "$tmp/$m.json"
    done
    python3 - "$t" "$r" "$auto" "$tmp" <<'PY'
import json, sys
t, r, auto, d = sys.argv[1:5]
def fig(m):
    c = json.load(open(f"{d}/{m}.json")).get(m)
    if not c or not c.get("quality"):
        return "(no set miluphcuda can evaluate)"
    q = c["quality"]
    st = f" s{c['crushcurve_style']}" if c["crushcurve_style"] is not None else ""
    return "%s%s chi2/dof %.3g, max rel. error %.3g, band %.2f, max|dln| %.3f" % (
        "DEG" if q["degenerate"] else "ok", st, q["chi2_dof"] if q["chi2_dof"] is not None else float("nan"),
        q["max_relative_error"], q["band_coverage"], c["max_abs_dln_table"] if c["max_abs_dln_table"] is not None else float("nan"))
print(f"{t} {r}: auto {auto} | sirono {fig('sirono')} | palpha {fig('palpha')}")
PY
  done
done
