#!/usr/bin/env bash
# Dry and moist wheat in the demo drum (moist_demo.toml): the surface tension of the seeds' liquid bridges at a few
# levels, each with the same seeds (the pour is the same up to the first bridge), one thread per run. Writes
# OUT/runs.csv (one row per run, from its results.json) and, from it, OUT/summary.md (AOR per level with its 95 %
# t interval over the seeds, and each level's difference from the dry drum with a Welch interval) and
# OUT/aor_vs_tension.svg.
#   examples/moist_wheat/run.sh [path/to/granum] [OUT_DIR]      (LEVELS="0 0.01 0.02", SEEDS="20240501 1 2 3 4")
# About 15 s per run on one core of the development machine: 15 runs in 4-5 min.
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
granum="${1:-build/bin/granum}"
out="${2:-runs/moist_wheat}"
levels="${LEVELS:-0 0.01 0.02}"
seeds="${SEEDS:-20240501 1 2 3 4}"
mkdir -p "$out"
for g in $levels; do
  for s in $seeds; do
    dir="$out/g${g}_$s"
    [ -f "$dir/results.json" ] && continue  # done in an earlier call: resumable
    if ! "$granum" run "$here/moist_demo.toml" --threads 1 --output "$dir" --force --set simulation.seed="$s" \
        --set observers.vtk.interval=100 \
        --set "interactions.\"wheat-wheat\".surface_tension=$g" \
        --set "interactions.\"wheat-steel\".surface_tension=$g" \
        --set "interactions.\"wheat-acrylic\".surface_tension=$g" > "$dir.log" 2>&1; then
      echo "surface tension $g, seed $s: failed (see $dir.log)"
    fi
  done
done
python3 "$here/summarise.py" "$out" "$levels" "$seeds"
