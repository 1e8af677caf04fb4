#!/usr/bin/env bash
# The paper's five calibration campaigns (examples/paper/studies/*.toml) run with the engine at the DEMO profile
# of the drum (examples/wheat_drum/demo.toml: 250 seeds in a 60 x 16 mm drum, wheat G softened to 1e5 Pa, 2.4 s;
# see examples/wheat_drum/README.md). Same designs (CCD, alpha = 2, 13 runs), same factors, same targets; only the
# base scenario is swapped with --scenario (and, at 45 deg, the tilt and the drum material set with --set).
# Outputs: the campaign folders under runs/paper_demo/ (big), and their tables, fits and optima copied here.
#   examples/paper/demo_campaigns/run.sh [build/bin/granum] [jobs]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../.." && pwd)
granum=$(realpath "${1:-$root/build/bin/granum}")
jobs=${2:-2}
demo="$root/examples/wheat_drum/demo.toml"
cd "$root"
run() {  # name study [--set ...]
  local name=$1 study=$2; shift 2
  "$granum" study run "$root/examples/paper/studies/$study" --scenario "$demo" --output "runs/paper_demo/$name" \
    --resume --jobs "$jobs" --threads 1 "$@" 2>&1 | tee "runs/paper_demo/$name.log" | grep -v "^\[" || true
  mkdir -p "$here/$name"
  cp "runs/paper_demo/$name/results.csv" "runs/paper_demo/$name/design.csv" "$here/$name/"
  cp runs/paper_demo/$name/fit_*.json runs/paper_demo/$name/optimum_*.json "$here/$name/" 2>/dev/null || true
}
mkdir -p runs/paper_demo
run particle_particle_90deg particle_particle_90deg.toml
for m in soil steel pla acrylic; do
  run "particle_material_45deg_$m" "particle_material_45deg_$m.toml" --set walls.drum.plate_angle_deg=45 \
    --set "walls.drum.base_material=\"$m\"" --set "walls.drum.shell_material=\"$m\""
done
