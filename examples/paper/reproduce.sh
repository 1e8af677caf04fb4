#!/usr/bin/env bash
# Reproduces the statistics of the paper (Tables 2, 9, 10, 11, Eq. 15) from its own tables.
# Run from the repository root:  examples/paper/reproduce.sh [path/to/granum]
# Outputs (JSON, terminal reports, SVG plots) go to examples/paper/out/.
set -euo pipefail
GRANUM=${1:-build/bin/granum}
D=share/data/paper
O=examples/paper/out
mkdir -p "$O"

# Table 2: one-way ANOVA of Table 1 per drum tilt angle (the printed Table 2 does NOT reproduce, see README).
"$GRANUM" study anova $D/table1_measured_aor.csv --group material --response aor_deg --by tilt_angle_deg \
  --json $O/table2_anova.json > $O/table2_anova.txt

# Eq. 15 and Table 9: quadratic model of Table 7 on the unrounded means of the 4 replicate columns.
"$GRANUM" study fit $D/table7_ccd_particle_particle.csv --factors A,B \
  --response rep1_deg,rep2_deg,rep3_deg,rep4_deg --name AOR_90_deg --model quadratic \
  --coded-low A=0.15,B=0.15 --coded-high A=0.45,B=0.45 \
  --json $O/table9_fit.json --csv $O/table9_anova.csv --plot-dir $O/table9_plots > $O/table9_fit.txt

# Table 10: quadratic model of Table 8 on the printed average column.
"$GRANUM" study fit $D/table8_ccd_particle_material.csv --factors D,E --response average_deg --name AOR_45_deg \
  --json $O/table10_fit.json --csv $O/table10_anova.csv --plot-dir $O/table10_plots > $O/table10_fit.txt

# Particle-particle calibration: target 36.17 deg (mean of Table 1 at 90 deg), published optimum (0.15, 0.36).
"$GRANUM" study optimize $O/table9_fit.json --target 36.17 --range A=0:0.6,B=0:0.6 --point A=0.15,B=0.36 \
  --json $O/optimize_36.17.json --plot-dir $O/optimize_36.17 > $O/optimize_36.17.txt

# Table 11: particle-material calibration per drum material at 45 deg (soil is unreachable).
for spec in Soil:61.32:0.51:0.38 Steel:46.30:0.40:0.33 PLA:40.31:0.30:0.35 Acrylic:43.65:0.36:0.29; do
  IFS=: read -r mat target d e <<< "$spec"
  "$GRANUM" study optimize $O/table10_fit.json --target "$target" --range D=0:0.6,E=0:0.6 --point D=$d,E=$e \
    --json $O/table11_$mat.json --plot-dir $O/table11_$mat > $O/table11_$mat.txt
done
echo "outputs in $O"
