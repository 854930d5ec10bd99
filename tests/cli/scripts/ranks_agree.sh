#!/bin/sh
# The same experiment on the DUSTCAKE package with 1 MPI rank and with 2 (mpirun -np 2 lmp: the domain split in
# two, ghost atoms and the package's reverse communication at work) gives the same numbers: every number of the
# JSON to TOL (seam_agree.py), and the sample file (when the command writes one through @OUT@) line for line, its # lines aside.
# usage: ranks_agree.sh DUSTCAKE PKG_LMP AGREE_PY OUTDIR TOL -- ARGS...   (@OUT@ in ARGS: the variant's prefix)
# Exit 77 (skipped) without the package's lmp or mpirun.
set -eu
dc=$1 lmp=$2 agree=$3 out=$4 tol=$5
shift 6
[ -x "$lmp" ] || { echo "SKIPPED: $lmp (LAMMPS with the DUSTCAKE package, scripts/build-lammps.sh) not found"; exit 77; }
command -v mpirun > /dev/null || { echo "SKIPPED: mpirun not found"; exit 77; }
rm -rf "$out" && mkdir -p "$out"
export DUSTCAKE_PKG_LMP="$lmp"
for r in 1 2; do
  v=embedded; [ $r = 2 ] && v=lammps   # seam_agree.py's names: embedded.json = 1 rank, lammps.json = 2 ranks
  args=""
  for a in "$@"; do args="$args '$(printf %s "$a" | sed "s|@OUT@|$out/r$r|g")'"; done
  eval "\"$dc\" $args --engine lammps --ranks $r --lammps-dir \"$out/decks$r\"" > "$out/$v.json" \
    || { echo "the run on $r rank(s) failed"; exit 1; }
done
n2=$(cat "$out"/decks2/*/log* "$out"/decks2/log* 2>/dev/null | grep -c "with 2 MPI tasks" || true)
[ "$n2" -gt 0 ] || { echo "no LAMMPS log of the 2-rank run says 2 MPI tasks"; exit 1; }
python3 "$agree" "$out" "$tol"
for f in "$out"/r1.*; do
  [ -e "$f" ] || continue
  g="$out/r2.${f##*/r1.}"
  grep -v '^#' "$f" > "$out/a.txt"; grep -v '^#' "$g" > "$out/b.txt"   # the comment lines name the run
  cmp -s "$out/a.txt" "$out/b.txt" || { echo "$f and $g differ"; diff "$out/a.txt" "$out/b.txt" | head -5; exit 1; }
done
echo "1 and 2 ranks agree ($n2 LAMMPS runs on 2 MPI tasks)"
