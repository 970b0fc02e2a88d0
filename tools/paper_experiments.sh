#!/usr/bin/env bash
# The paper's experiments (sections 3.3-4.3, figs. 3-8) on the original model's basis library and
# on this body's own, then one report beside the paper's numbers:
#
#     tools/paper_experiments.sh [OUT] [WORKERS]      (run from the repository root, env sourced)
#
# OUT (default out/experiments) gets one folder per run and report.md. Each run is deterministic;
# a run whose summary.json exists is skipped, so an interrupted script resumes where it stopped.
set -euo pipefail
OUT=${1:-out/experiments}
WORKERS=${2:-2}

run() {   # run FOLDER ARGS...: one experiment into OUT/FOLDER unless it is done
  local folder=$1; shift
  if [[ -f "$OUT/$folder/summary.json" ]]; then echo "done already: $folder"; return; fi
  flexgait experiment "$@" --out "$OUT/$folder"
}

run transfer-original transfer --library original --duration 20 --workers "$WORKERS"
for lib in original own; do
  run "pca-$lib" pca --library "$lib"
  run "generalization-coarse-$lib" generalization --grid 19 --library "$lib" --workers "$WORKERS"
  run "generalization-fine-$lib" generalization --grid 340 --library "$lib" --workers "$WORKERS"
  run "transitions-$lib" transitions --library "$lib" --workers "$WORKERS"
  run "random-transitions-$lib" random-transitions --library "$lib" --workers "$WORKERS"
done
flexgait experiment report --from "$OUT" --out "$OUT/report.md"
