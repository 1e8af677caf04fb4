#!/usr/bin/env python3
"""Summarise the five demo-scale campaigns (run.sh) next to the paper: fit statistics, significant terms, the
target's solution set and the model's prediction at the paper's calibrated point (granum study optimize --point).
Writes summary.md beside this file. Usage: summarize.py [granum]"""
import json, os, subprocess, sys

here = os.path.dirname(os.path.abspath(__file__))
granum = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "../../../build/bin/granum")
# name, factors, target (deg), the paper's calibrated point (Table 11 / text)
steps = [("particle_particle_90deg", ("A", "B"), 36.17, (0.15, 0.36)),
         ("particle_material_45deg_soil", ("D", "E"), 61.32, (0.51, 0.38)),
         ("particle_material_45deg_steel", ("D", "E"), 46.30, (0.40, 0.33)),
         ("particle_material_45deg_pla", ("D", "E"), 40.31, (0.30, 0.35)),
         ("particle_material_45deg_acrylic", ("D", "E"), 43.65, (0.36, 0.29))]
rows = []
for name, (f1, f2), target, (p1, p2) in steps:
    d = os.path.join(here, name)
    fit = json.load(open(os.path.join(d, "fit_aor.json")))
    anova = {a["source"]: a for a in fit["anova"]}
    out = os.path.join(d, "optimum_at_paper_point.json")
    subprocess.run([granum, "study", "optimize", os.path.join(d, "fit_aor.json"), "--target", str(target),
                    "--range", f"{f1}=0:0.6,{f2}=0:0.6", "--point", f"{f1}={p1},{f2}={p2}", "--json", out],
                   check=True, stdout=subprocess.DEVNULL)
    opt = json.load(open(out))
    pt = opt.get("point", {})
    sig = [t for t in (f1, f2, f1 + f2, f1 + "2", f2 + "2") if t in anova and anova[t].get("p") is not None and anova[t]["p"] < 0.05]
    rng = opt.get("solution_ranges", {})
    reach = "yes" if opt.get("reachable") else "NO (model range %.1f-%.1f)" % (opt["responses"][0]["model_min"], opt["responses"][0]["model_max"])
    rows.append(f"| {name} | {fit['r2']:.3f} | {fit['pred_r2']:.3f} | {anova['Lack of Fit']['p']:.3f} | "
                f"{', '.join(sig) or 'none'} | {target} | {reach} | "
                + (f"{f1} {rng[f1][0]:.3f}-{rng[f1][1]:.3f}, {f2} {rng[f2][0]:.3f}-{rng[f2][1]:.3f}" if f1 in rng else "-")
                + f" | ({p1}, {p2}) -> {pt.get('predicted', float('nan')):.2f} |")
with open(os.path.join(here, "summary.md"), "w") as o:
    o.write("| campaign | R² | pred R² | lack-of-fit p | terms p < 0.05 | target (°) | reachable | solution set | paper's point → predicted AOR (°) |\n")
    o.write("|---|---|---|---|---|---|---|---|---|\n")
    o.write("\n".join(rows) + "\n")
print(open(os.path.join(here, "summary.md")).read())
