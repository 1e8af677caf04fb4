#!/usr/bin/env bash
# The response surface of Granum's full-scale runs at the nine distinct points of Table 7 (the vertical steel drum,
# the paper's G), fitted and optimised exactly as the paper's EDEM surface (examples/paper/reproduce.sh): a
# quadratic in A and B coded on 0.15..0.45, the target 36.17 deg (the mean measured AOR at 90 deg), the box
# 0..0.6. Granum has one run per point, EDEM five at the centre and one elsewhere.
#   examples/paper/validation/surface.sh [GRANUM]      (from the repository root) -> examples/paper/validation/surface/
set -euo pipefail
granum=${1:-build/bin/granum}
here=examples/paper/validation
out=$here/surface
mkdir -p "$out"
python3 - "$here/validation.csv" "$out/granum_table7.csv" <<'PY'
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1]))
        if float(r["plate_angle_deg"]) == 90.0 and float(r["G_Pa"]) == 1.13e7 and r["edem_aor_deg"]]
with open(sys.argv[2], "w") as f:
    f.write("A,B,aor_deg,edem_mean_deg,run\n")
    for r in sorted(rows, key=lambda r: (float(r["A"]), float(r["B"]))):
        f.write(f'{float(r["A"]):g},{float(r["B"]):g},{r["granum_aor_deg"]},{r["edem_aor_deg"]},{r["run"]}\n')
if len(rows) != 9:
    sys.exit(f"expected the 9 distinct Table 7 points, found {len(rows)}")
PY
"$granum" study fit "$out/granum_table7.csv" --factors A,B --response aor_deg --name AOR_90_granum --model quadratic \
  --coded-low A=0.15,B=0.15 --coded-high A=0.45,B=0.45 --json "$out/granum_fit.json" --plot-dir "$out/granum_plots" \
  > "$out/granum_fit.txt"
"$granum" study optimize "$out/granum_fit.json" --target 36.17 --range A=0:0.6,B=0:0.6 --point A=0.15,B=0.36 \
  --json "$out/granum_optimize_36.17.json" --plot-dir "$out/granum_optimize_36.17" > "$out/granum_optimize_36.17.txt"
echo "outputs in $out"
