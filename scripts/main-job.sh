#!/usr/bin/env bash
# The main job: install dependencies, build the command-line tool (only it: BUILD_TARGET=dustcake_cli), and build
# the silica-pd08 material table (r0 = 0.6 um) with `dustcake table build` into out/silica-pd08/ (table.h5,
# table.csv, RECIPE.md, plots, build.json), ending with a short summary (files, headline values, warnings); then
# `dustcake validate` (the engine against the closed forms) into out/validate-silica-pd08/.
# Quality: MAIN_QUALITY=quick (default: 2 seeds x 250 grains, minutes on 2 cores) or standard (5 x 400 to phi 0.62,
# the quality of the shipped tables, ~25 min on 2 idle cores for silica); threads: MAIN_THREADS (default 2).
# Progress lines go to stderr whenever it is a terminal. What each step costs: README "The main job".
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
BUILD_TARGET=dustcake_cli bash scripts/build.sh
./build/bin/dustcake analytic --material silica-pd08
bash scripts/build-tables.sh --quality "${MAIN_QUALITY:-quick}" --threads "${MAIN_THREADS:-2}" --out-dir out silica-pd08
# The engine against the closed forms for the same material (exit 1 if a check fails).
./build/bin/dustcake validate --quick --material silica-pd08 -o out/validate-silica-pd08
echo "main job: table in out/silica-pd08/, validation report in out/validate-silica-pd08/report.html"
