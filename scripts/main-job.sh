#!/usr/bin/env bash
# The main job: install dependencies, build, and produce the silica-pd08 material properties from the
# built-in defaults. (Until the table layer lands this prints the closed-form properties; see README.)
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh
./build/bin/dustcake analytic --material silica-pd08
