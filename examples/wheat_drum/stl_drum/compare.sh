#!/usr/bin/env bash
# The STL drum against the analytic drum at demo scale: 5 seeds each (about 30 s and 15 s per run on one core).
#   examples/wheat_drum/stl_drum/compare.sh [path/to/granum] [OUT_DIR]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
granum="${1:-build/bin/granum}"
out="${2:-runs/stl_vs_analytic}"
mkdir -p "$out"
for seed in 20240501 11 12 13 14; do
  "$granum" run "$here/demo_stl.toml" --threads 1 --set simulation.seed=$seed --output "$out/stl_$seed" --force > /dev/null 2>&1 &
  "$granum" run "$here/demo_analytic_steel.toml" --threads 1 --set simulation.seed=$seed --output "$out/analytic_$seed" --force > /dev/null 2>&1
  wait
done
python3 - "$out" <<'PY'
import json, math, statistics as st, sys
out = sys.argv[1]
seeds = (20240501, 11, 12, 13, 14)
r = {k: [json.load(open(f"{out}/{k}_{s}/results.json"))["results"]["aor.aor_mean_deg"] for s in seeds]
     for k in ("stl", "analytic")}
for k, v in r.items():
    print(f"{k:9s}", " ".join(f"{x:6.2f}" for x in v), f" mean {st.mean(v):.2f}  run-to-run sd {st.stdev(v):.2f} deg")
a, b = r["stl"], r["analytic"]
se = math.sqrt(st.variance(a) / len(a) + st.variance(b) / len(b))
print(f"difference {st.mean(a) - st.mean(b):+.2f} deg, standard error {se:.2f}, Welch t {(st.mean(a) - st.mean(b)) / se:.2f}")
PY
