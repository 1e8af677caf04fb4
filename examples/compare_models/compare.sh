#!/usr/bin/env bash
# Teaching comparison on the demo drum (examples/wheat_drum/demo.toml: 250 seeds, 60 x 16 mm, 12 rpm, G softened):
#   hertz_cdt    Hertz-Mindlin (no slip) + CDT rolling friction   (EDEM standard, the paper's model)
#   hertz_epsd   Hertz-Mindlin + EPSD rolling friction            (elastic-plastic spring-dashpot, EDEM type C)
#   linear_cdt   linear spring-dashpot + Coulomb + CDT rolling     (collision time 0.5 ms, see README.md)
#   linear_epsd  linear spring-dashpot + Coulomb + EPSD rolling
#   hertz_cdt_liggghts  Hertz-Mindlin + CDT on the relative spin, lever R*, elastic F_n (LIGGGHTS' cdt)
#   hertz_cdt_radius    Hertz-Mindlin + CDT (own spin) with the sphere radius as lever instead of the COM distance
# each with the same seeds (same pour), one thread per run, and prints the angle of repose, the coordination number
# and the wall time side by side; writes OUT/runs.csv, then (summarise.py) OUT/summary.{md,csv} and OUT/compare.svg
# (bar charts with value axes; AOR with its 95 % interval over the seeds).
#   examples/compare_models/compare.sh [path/to/granum] [OUT_DIR]        (SEEDS="20240501 1 2" by default)
# A law of one's own joins the table (and is compared with hertz_cdt) with
#   EXTRA_MODEL=name EXTRA_SET="--set contact.type=... ..." compare.sh ...   (MODELS="hertz_cdt name" runs a subset)
# (docs/writing-a-plugin.md).
# About 6 models x 3 seeds x 10-15 s = 3-5 min on one core (SEEDS="..." for more).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
granum="${1:-build/bin/granum}"
out="${2:-runs/compare_models}"
seeds="${SEEDS:-20240501 1 2}"
demo="$here/../wheat_drum/demo.toml"
mkdir -p "$out"

declare -A overrides=(
  [hertz_cdt]="--set contact.rolling=cdt"
  [hertz_epsd]="--set contact.rolling=epsd"
  [linear_cdt]="--set contact.type=linear_coulomb --set contact.collision_time=5e-4 --set contact.rolling=cdt"
  [linear_epsd]="--set contact.type=linear_coulomb --set contact.collision_time=5e-4 --set contact.rolling=epsd"
  [hertz_cdt_liggghts]="--set contact.rolling=cdt --set contact.semantics=liggghts"
  [hertz_cdt_radius]="--set contact.rolling=cdt --set contact.lever=radius"
)
models="hertz_cdt hertz_epsd linear_cdt linear_epsd hertz_cdt_liggghts hertz_cdt_radius"
if [ -n "${EXTRA_MODEL:-}" ]; then
  overrides[$EXTRA_MODEL]="${EXTRA_SET:?EXTRA_SET: the --set options of $EXTRA_MODEL}"
  models="$models $EXTRA_MODEL"
fi
models="${MODELS:-$models}"
for m in $models; do
  for s in $seeds; do
    # The coordination number is averaged over the rotating bed (from 1 s, when the first AOR picture is taken),
    # not over the pour; no VTK frames and no pictures except the last one are needed for the table.
    # shellcheck disable=SC2086
    if ! "$granum" run "$demo" --threads 1 --output "$out/${m}_$s" --force --set simulation.seed="$s" \
        --set observers.energy.average_from=1.0 --set observers.vtk.interval=100 ${overrides[$m]} \
        > "$out/${m}_$s.log" 2>&1; then
      echo "$m seed $s failed (see $out/${m}_$s.log)"
    fi
  done
done

# Every run's numbers from its results.json into OUT/runs.csv; the tables and the picture are made from that file
# (summarise.py), so they can be remade without running the drums again.
python3 - "$out" "$models" "$seeds" <<'PY'
import json, math, os, sys
out, models, seeds = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
runs = []
for m in models:
    for s in seeds:
        p = os.path.join(out, f"{m}_{s}", "results.json")
        if not os.path.exists(p):
            continue
        j = json.load(open(p)); r = j["results"]
        runs.append(dict(model=m, seed=s, aor=r.get("aor.aor_mean_deg", math.nan), aor_sd=r.get("aor.aor_sd_deg", math.nan),
                         r2=r.get("aor.aor_r2_min", math.nan), cn=r.get("energy.coordination_number_mean", math.nan),
                         flat=r.get("regime.flat_fraction", math.nan), steps=j["steps"], dt=j["dt_s"], wall=j["wall_time_s"]))
with open(os.path.join(out, "runs.csv"), "w") as f:
    f.write("model,seed,aor_mean_deg,aor_sd_deg,aor_r2_min,coordination_number_mean,regime_flat_fraction,steps,dt_s,wall_time_s\n")
    for x in runs:
        f.write(f"{x['model']},{x['seed']},{x['aor']:.3f},{x['aor_sd']:.3f},{x['r2']:.3f},{x['cn']:.3f},{x['flat']:.3f},"
                f"{x['steps']},{x['dt']:.4g},{x['wall']:.2f}\n")
PY
python3 "$here/summarise.py" "$out" "$models"
