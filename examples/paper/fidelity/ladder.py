#!/usr/bin/env python3
"""The fidelity ladder: the AOR of one drum profile at several wheat shear moduli and drum conditions, over seeds,
with a 95 % t-interval per row and the wall time each run cost. Appends to ladder.csv (a row per run) and rewrites
ladder.md (a row per profile x G x condition; a seed run more than once counts once, with its latest run).

  ladder.py GRANUM [--profile demo|full] [--G 1e5,1e6,1.13e7] [--conditions v,t02,t06] [--seeds 1,2,3]
            [--threads 1] [--runs DIR] [--set key=value]...

Conditions: v = vertical steel drum at the paper's calibrated values; t02 / t06 = the drum tilted to 45 deg with
the wheat-steel static friction 0.2 / 0.6 (everything else as v).
"""
import argparse, csv, json, math, os, subprocess, sys, time

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.abspath(os.path.join(here, "../../.."))
ap = argparse.ArgumentParser()
ap.add_argument("granum"); ap.add_argument("--profile", default="demo"); ap.add_argument("--G", default="1e5,1e6,1.13e7")
ap.add_argument("--conditions", default="v,t02,t06"); ap.add_argument("--seeds", default="1,2,3")
ap.add_argument("--threads", default="1"); ap.add_argument("--runs", default=os.path.join(root, "runs", "fidelity"))
ap.add_argument("--set", action="append", default=[])
a = ap.parse_args()
scenario = {"demo": "examples/wheat_drum/demo.toml", "full": "examples/wheat_drum/base.toml"}.get(a.profile, a.profile)
conditions = {"v": [], "t02": ["walls.drum.plate_angle_deg=45.0", 'interactions."wheat-steel".static_friction=0.2'],
              "t06": ["walls.drum.plate_angle_deg=45.0", 'interactions."wheat-steel".static_friction=0.6']}
commit = subprocess.run(["git", "-C", root, "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
csv_path = os.path.join(here, "ladder.csv")
fields = ["profile", "G", "condition", "seed", "aor_deg", "aor_sd_deg", "samples", "samples_invalid", "bodies",
          "wall_s", "threads", "commit", "sets"]
new = not os.path.exists(csv_path)
with open(csv_path, "a", newline="") as f:
    w = csv.DictWriter(f, fieldnames=fields)
    if new: w.writeheader()
    for G in a.G.split(","):
        for c in a.conditions.split(","):
            for seed in a.seeds.split(","):
                os.makedirs(a.runs, exist_ok=True)
                out = os.path.join(a.runs, f"{os.path.basename(scenario).split('.')[0]}_G{G}_{c}_s{seed}")
                sets = [f"materials.wheat.shear_modulus={G}", f"simulation.seed={seed}"] + conditions[c] + a.set
                args = [a.granum, "run", os.path.join(root, scenario), "--output", out, "--force", "--threads", a.threads]
                for s in sets: args += ["--set", s]
                t0 = time.time()
                with open(out + ".log", "w") as log:
                    rc = subprocess.run(args, stdout=log, stderr=subprocess.STDOUT).returncode
                wall = time.time() - t0
                if rc != 0:
                    print(f"ladder: run failed ({rc}): {out}.log", file=sys.stderr); continue
                r = json.load(open(os.path.join(out, "results.json")))
                res = r["results"]
                row = {"profile": a.profile, "G": G, "condition": c, "seed": seed, "aor_deg": res["aor.aor_mean_deg"],
                       "aor_sd_deg": res["aor.aor_sd_deg"], "samples": res["aor.samples"],
                       "samples_invalid": res.get("aor.samples_invalid", 0), "bodies": r["bodies"],
                       "wall_s": round(wall, 1), "threads": a.threads, "commit": commit, "sets": " ".join(a.set)}
                w.writerow(row); f.flush()
                print(f"{a.profile} G={G} {c} seed {seed}: AOR {row['aor_deg']:.2f} deg ({wall:.0f} s)", flush=True)

# The summary: mean and 95 % t-interval over seeds per profile, G and condition.
T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262}
rows = list(csv.DictReader(open(csv_path)))
# One row per seed: a seed run again (a later commit, the same point) replaces its earlier row in the summary, so a
# repeated run is never counted as another independent seed (ladder.csv keeps every run).
latest = {}
for r in rows:
    if r["aor_deg"] in ("", "nan"): continue
    latest[(r["profile"], float(r["G"]), r["condition"], r["sets"], r["seed"])] = r
groups = {}
for r in latest.values():
    groups.setdefault((r["profile"], r["G"], r["condition"], r["sets"]), []).append(r)
lines = ["| profile | G (Pa) | condition | seeds | AOR mean (°) | 95 % interval (°) | wall per run (s, threads) |",
         "|---|---|---|---|---|---|---|"]
for (p, G, c, sets), rs in sorted(groups.items(), key=lambda kv: (kv[0][0], float(kv[0][1]), kv[0][2])):
    x = [float(r["aor_deg"]) for r in rs]
    n = len(x); m = sum(x) / n
    if n > 1:
        sd = math.sqrt(sum((v - m) ** 2 for v in x) / (n - 1)); h = T975.get(n - 1, 2.0) * sd / math.sqrt(n)
        ci = f"{m - h:.1f} – {m + h:.1f}"
    else:
        ci = "one run"
    wall = sum(float(r["wall_s"]) for r in rs) / n
    lines.append(f"| {p}{' ' + sets if sets else ''} | {float(G):.3g} | {c} | {n} | {m:.2f} | {ci} | {wall:.0f} ({rs[0]['threads']}) |")
open(os.path.join(here, "ladder.md"), "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
