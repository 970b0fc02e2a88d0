#!/usr/bin/env bash
# The paper's experiments (sections 3.3-4.3, figs. 3-8) on the original model's basis library and
# on this body's own, each with the paper's interpolation (original) and this project's (simplex),
# then one report beside the paper's numbers:
#
#     tools/paper_experiments.sh [OUT] [WORKERS]      (run from the repository root, env sourced)
#
# OUT (default out/experiments) gets one folder per run and report.md. Each run is deterministic;
# a run whose summary.json exists is skipped, so an interrupted script resumes where it stopped.
# Besides the paper's: "generalization-switch-*", each fine-grid target reached by a live switch
# from the shipped self_selected set at 10 s (25 s walks), as a gait command reaches it; and
# "generalization-*basis-*", the library's own points as targets, from rest and by that switch
# (both methods give a basis point its own set, so one method). Transitions: the paper's, through
# basis points ("transitions-*-basis"), and through interpolated targets, by each method.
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
  run "generalization-basis-$lib" generalization --grid basis --library "$lib" --workers "$WORKERS"
  run "generalization-switch-basis-$lib" generalization --grid basis --library "$lib" --workers "$WORKERS" \
      --duration 25 --switch-from self_selected --switch-at 10
  for method in original simplex; do
    sfx=""; [[ $method == original ]] || sfx="-$method"
    m=(--library "$lib" --method "$method" --workers "$WORKERS")
    run "generalization-coarse-$lib$sfx" generalization --grid 19 "${m[@]}"
    run "generalization-fine-$lib$sfx" generalization --grid 340 "${m[@]}"
    run "generalization-switch-fine-$lib$sfx" generalization --grid 340 "${m[@]}" --duration 25 \
        --switch-from self_selected --switch-at 10
    run "transitions-$lib$sfx" transitions "${m[@]}" --points interpolated
  done
  run "transitions-$lib-basis" transitions --library "$lib" --points basis --workers "$WORKERS"
  run "transitions-$lib-basis-blend0s" transitions --library "$lib" --points basis --blend 0 --workers "$WORKERS"
done
for lib in original own; do      # the longest runs last
  for method in original simplex; do
    sfx=""; [[ $method == original ]] || sfx="-$method"
    run "random-transitions-$lib$sfx" random-transitions --library "$lib" --method "$method" --workers "$WORKERS"
  done
done
flexgait experiment report --from "$OUT" --out "$OUT/report.md"
