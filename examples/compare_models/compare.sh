#!/bin/sh
# Teaching comparison on the demo drum (examples/wheat_drum/demo.toml: 250 seeds, 60 x 16 mm, G softened):
#   1. Hertz-Mindlin (no slip) + CDT rolling friction   (EDEM standard, the paper's model)
#   2. Hertz-Mindlin + EPSD rolling friction            (elastic-plastic spring-dashpot, EDEM type C)
#   3. linear spring-dashpot + Coulomb + CDT rolling     (collision time 0.5 ms, about the Hertz one at 1 m/s)
# and prints AOR, coordination number and wall time side by side. Usage: compare.sh [GRANUM] [OUTDIR]
set -e
G=${1:-build/bin/granum}
OUT=${2:-runs/compare_models}
HERE=$(dirname "$0")
DEMO="$HERE/../wheat_drum/demo.toml"
mkdir -p "$OUT"
run() {  # name, overrides...
  name=$1; shift
  "$G" run "$DEMO" --output "$OUT/$name" --force "$@" > "$OUT/$name.log" 2>&1 || { echo "$name failed (see $OUT/$name.log)"; return; }
}
run hertz_cdt
run hertz_epsd --set contact.rolling=epsd
run linear_cdt --set contact.type=linear_coulomb --set contact.collision_time=5e-4 --set contact.rolling=cdt
python3 - "$OUT" <<'PY'
import json, sys, os
out = sys.argv[1]
print(f"{'model':<12} {'AOR (deg)':>10} {'sd':>6} {'coord. no.':>11} {'wall time (s)':>14}")
for name in ("hertz_cdt", "hertz_epsd", "linear_cdt"):
    p = os.path.join(out, name, "results.json")
    if not os.path.exists(p):
        print(f"{name:<12} (no results)"); continue
    j = json.load(open(p)); r = j["results"]
    print(f"{name:<12} {r.get('aor.aor_mean_deg', float('nan')):>10.2f} {r.get('aor.aor_sd_deg', float('nan')):>6.2f} "
          f"{r.get('energy.coordination_number_mean', float('nan')):>11.2f} {j['wall_time_s']:>14.1f}")
PY
