#!/usr/bin/env bash
# Uncertainty of the paper's calibration: the 90° posterior with its identifiability report (and a synthetic
# heap test as candidate separating experiment), and the joint calibration of the eight drums.
# Run from the repository root:  examples/paper/uncertainty/run.sh [path/to/granum]
# Needs examples/paper/out/table9_fit.json and table10_fit.json (examples/paper/reproduce.sh writes them).
set -euo pipefail
GRANUM=${1:-build/bin/granum}
D=share/data/paper
U=examples/paper/uncertainty
O=$U/out
mkdir -p "$O"

# The synthetic heap test's surface (SYNTHETIC data, see the CSV header): the candidate that sees B.
"$GRANUM" study fit $U/synthetic_heap_ccd.csv --factors A,B --response heap_aor_deg --name heap_AOR \
  --coded-low A=0.15,B=0.15 --coded-high A=0.45,B=0.45 --json $O/heap_fit.json > $O/heap_fit.txt

# 90°: Eq. 15 surface against the 20 measured values at 90° (the paper's pooled target 36.17).
"$GRANUM" study posterior examples/paper/out/table9_fit.json --data $D/table1_measured_aor.csv --response aor_deg \
  --where tilt_angle_deg=90 --range A=0:0.6,B=0:0.6 --seed 1 \
  --candidate heap_test=$O/heap_fit.json:0.5:5 \
  --thin 20 --json $O/posterior_90.json --svg $O/posterior_90.svg --samples $O/posterior_90_samples.csv > $O/posterior_90.txt

# Joint: eight drums, shared A, B, per-material D, E; compared with the sequential procedure.
"$GRANUM" study joint $U/joint_drums.toml --seed 1 --iterations 400000 --json $O/joint_drums.json --svg $O/joint_drums_AB.svg \
  > $O/joint_drums.txt
echo "outputs in $O"
