#!/usr/bin/env bash
# Teaching comparison on the demo drum (examples/wheat_drum/demo.toml: 250 seeds, 60 x 16 mm, 12 rpm, G softened):
#   hertz_cdt    Hertz-Mindlin (no slip) + CDT rolling friction   (EDEM standard, the paper's model)
#   hertz_epsd   Hertz-Mindlin + EPSD rolling friction            (elastic-plastic spring-dashpot, EDEM type C)
#   linear_cdt   linear spring-dashpot + Coulomb + CDT rolling     (collision time 0.5 ms, see README.md)
#   linear_epsd  linear spring-dashpot + Coulomb + EPSD rolling
# each with the same seeds (same pour), one thread per run, and prints the angle of repose, the coordination number
# and the wall time side by side; writes OUT/summary.{md,csv}, OUT/runs.csv and OUT/compare.svg (bar chart).
#   examples/compare_models/compare.sh [path/to/granum] [OUT_DIR]        (SEEDS="20240501 1 2" by default)
# About 4 models x 3 seeds x 10-15 s = 2-3 min on one core.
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
)
models="hertz_cdt hertz_epsd linear_cdt linear_epsd"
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

python3 - "$out" "$models" "$seeds" <<'PY'
import json, math, os, statistics as st, sys
out, models, seeds = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
label = {"hertz_cdt": "Hertz-Mindlin + CDT", "hertz_epsd": "Hertz-Mindlin + EPSD",
         "linear_cdt": "linear + CDT", "linear_epsd": "linear + EPSD"}
runs, summ = [], []
for m in models:
    rows = []
    for s in seeds:
        p = os.path.join(out, f"{m}_{s}", "results.json")
        if not os.path.exists(p):
            continue
        j = json.load(open(p)); r = j["results"]
        rows.append(dict(model=m, seed=s, aor=r.get("aor.aor_mean_deg", math.nan), aor_sd=r.get("aor.aor_sd_deg", math.nan),
                         r2=r.get("aor.aor_r2_min", math.nan), cn=r.get("energy.coordination_number_mean", math.nan),
                         flat=r.get("regime.flat_fraction", math.nan), steps=j["steps"], dt=j["dt_s"], wall=j["wall_time_s"]))
    runs += rows
    if not rows:
        summ.append(dict(model=m, n=0)); continue
    sd = lambda v: st.stdev(v) if len(v) > 1 else math.nan
    a = [x["aor"] for x in rows]; c = [x["cn"] for x in rows]; w = [x["wall"] for x in rows]
    summ.append(dict(model=m, n=len(rows), aor=st.mean(a), aor_sd=sd(a), aor_se=sd(a) / math.sqrt(len(a)),
                     pic_sd=st.mean([x["aor_sd"] for x in rows]), cn=st.mean(c), cn_sd=sd(c), wall=st.mean(w),
                     steps=rows[0]["steps"], dt=rows[0]["dt"], flat=st.mean([x["flat"] for x in rows])))

with open(os.path.join(out, "runs.csv"), "w") as f:
    f.write("model,seed,aor_mean_deg,aor_sd_deg,aor_r2_min,coordination_number_mean,regime_flat_fraction,steps,dt_s,wall_time_s\n")
    for x in runs:
        f.write(f"{x['model']},{x['seed']},{x['aor']:.3f},{x['aor_sd']:.3f},{x['r2']:.3f},{x['cn']:.3f},{x['flat']:.3f},"
                f"{x['steps']},{x['dt']:.4g},{x['wall']:.2f}\n")
with open(os.path.join(out, "summary.csv"), "w") as f:
    f.write("model,runs,aor_deg,aor_run_to_run_sd_deg,aor_picture_sd_deg,coordination_number,coordination_number_sd,"
            "wall_time_per_run_s,steps,dt_s\n")
    for x in summ:
        if x["n"]:
            f.write(f"{x['model']},{x['n']},{x['aor']:.2f},{x['aor_sd']:.2f},{x['pic_sd']:.2f},{x['cn']:.3f},{x['cn_sd']:.3f},"
                    f"{x['wall']:.1f},{x['steps']},{x['dt']:.4g}\n")
md = ["| model | runs | AOR (deg), mean ± run-to-run sd | coordination number | wall time per run (s) | steps |",
      "|---|---|---|---|---|---|"]
for x in summ:
    if x["n"]:
        md.append(f"| {label.get(x['model'], x['model'])} | {x['n']} | {x['aor']:.2f} ± {x['aor_sd']:.2f} | "
                  f"{x['cn']:.2f} ± {x['cn_sd']:.2f} | {x['wall']:.1f} | {x['steps']} |")
    else:
        md.append(f"| {label.get(x['model'], x['model'])} | 0 | (failed) | | | |")
open(os.path.join(out, "summary.md"), "w").write("\n".join(md) + "\n")
print("\n".join(md))
print(f"\nper run: {out}/runs.csv; seeds {' '.join(seeds)}; total wall time of the runs {sum(x['wall'] for x in runs):.0f} s")

# Bar chart (plain SVG): AOR with its run-to-run sd, coordination number, wall time per run.
ok = [x for x in summ if x["n"]]
panels = [("angle of repose (deg)", "aor", "aor_sd"), ("coordination number", "cn", "cn_sd"),
          ("wall time per run (s, 1 thread)", "wall", None)]
colour = {"hertz_cdt": "#1f77b4", "hertz_epsd": "#6baed6", "linear_cdt": "#d62728", "linear_epsd": "#fc9272"}
W, H, pw, top, base = 900, 380, 280, 50, 300
svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
       f'<rect width="{W}" height="{H}" fill="white"/>',
       f'<text x="{W/2}" y="20" text-anchor="middle" font-size="14">Demo drum (60 x 16 mm, 250 seeds, 12 rpm): '
       f'{len(seeds)} seeds per model, error bars = run-to-run sd</text>']
for k, (title, key, err) in enumerate(panels):
    x0 = 20 + k * (pw + 20)
    vmax = max(x[key] + (x[err] if err and not math.isnan(x[err]) else 0) for x in ok) * 1.15
    scale = (base - top) / vmax
    svg.append(f'<text x="{x0 + pw/2}" y="{top - 12}" text-anchor="middle">{title}</text>')
    svg.append(f'<line x1="{x0}" y1="{base}" x2="{x0 + pw}" y2="{base}" stroke="black"/>')
    bw = pw / len(ok)
    for i, x in enumerate(ok):
        v = x[key]; h = v * scale; bx = x0 + i * bw + 0.15 * bw
        svg.append(f'<rect x="{bx:.1f}" y="{base - h:.1f}" width="{0.7 * bw:.1f}" height="{h:.1f}" fill="{colour.get(x["model"], "grey")}"/>')
        if err and not math.isnan(x[err]):
            e = x[err] * scale; cx = bx + 0.35 * bw
            svg.append(f'<line x1="{cx:.1f}" y1="{base - h - e:.1f}" x2="{cx:.1f}" y2="{base - h + e:.1f}" stroke="black"/>')
            svg.append(f'<line x1="{cx - 5:.1f}" y1="{base - h - e:.1f}" x2="{cx + 5:.1f}" y2="{base - h - e:.1f}" stroke="black"/>')
            svg.append(f'<line x1="{cx - 5:.1f}" y1="{base - h + e:.1f}" x2="{cx + 5:.1f}" y2="{base - h + e:.1f}" stroke="black"/>')
        svg.append(f'<text x="{bx + 0.35 * bw:.1f}" y="{base - h - (x[err] * scale if err and not math.isnan(x[err]) else 0) - 4:.1f}" '
                   f'text-anchor="middle" font-size="11">{v:.1f}</text>')
        name = label.get(x["model"], x["model"]).replace("Hertz-Mindlin", "HM")
        svg.append(f'<text x="{bx + 0.35 * bw:.1f}" y="{base + 16}" text-anchor="middle" font-size="11">{name.split(" + ")[0]}</text>')
        svg.append(f'<text x="{bx + 0.35 * bw:.1f}" y="{base + 30}" text-anchor="middle" font-size="11">{name.split(" + ")[-1]}</text>')
svg.append(f'<text x="{W/2}" y="{H - 12}" text-anchor="middle" font-size="11" fill="#555">paper target (full-scale drum, '
           f'vertical): 36.17 deg; the demo is not expected to match it</text>')
svg.append("</svg>")
open(os.path.join(out, "compare.svg"), "w").write("\n".join(svg) + "\n")
print(f"picture: {out}/compare.svg")
PY
