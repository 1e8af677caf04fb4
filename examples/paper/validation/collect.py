#!/usr/bin/env python3
"""Collects the full-scale validation runs (run_point.sh) into validation.csv and validation.md: Granum's AOR with
its interval over the run's four pictures, the paper's EDEM result at the same point (Table 7 for the vertical
drum over A, B; Table 8 for the tilted one over D, E: the mean of its four columns, and their range); the commit
and the wall time of each run.

  collect.py RUNS_DIR [RUNS_DIR ...]     (each a run folder of run_point.sh)

A row of the existing validation.csv whose run is not among the folders given is kept as it is (its run folder
may be gone: beds and checkpoints do not outlive the machine they ran on); a folder given replaces its row.
"""
import csv, json, math, os, subprocess, sys

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.abspath(os.path.join(here, "../../.."))
paper = os.path.join(root, "share/data/paper")
def by_point(file, x, y):
    """EDEM's runs at each design point: the centre point has five (each the mean of four drums)."""
    out = {}
    for r in csv.DictReader(open(os.path.join(paper, file))):
        out.setdefault((float(r[x]), float(r[y])), []).append(r)
    return out
t7 = by_point("table7_ccd_particle_particle.csv", "A", "B")
t8 = by_point("table8_ccd_particle_material.csv", "D", "E")
T975 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571}
def typed(r):
    """A row read back from validation.csv, with the types the rows computed here have."""
    out = {}
    for k, v in r.items():
        if k in ("commit", "run"): out[k] = v
        elif k == "restarted": out[k] = v == "True"
        elif v == "": out[k] = None
        elif k in ("samples", "edem_runs", "wall_s", "threads"): out[k] = int(float(v))
        else: out[k] = float(v)
    return out
previous = []
csv_path = os.path.join(here, "validation.csv")
if os.path.exists(csv_path):
    previous = [typed(r) for r in csv.DictReader(open(csv_path))]
rows = []
for run in sys.argv[1:]:
    res = json.load(open(os.path.join(run, "results.json")))
    sc = open(os.path.join(run, "scenario.resolved.toml")).read()
    def value(section, key):
        import re
        m = re.search(r'^\[' + re.escape(section) + r'\]\n((?:[^\[].*\n)*)', sc, re.M)
        m2 = re.search(r'^' + key + r' = (.*)$', m.group(1), re.M)
        return float(m2.group(1))
    angle = value('walls.drum', 'plate_angle_deg')
    D = value('interactions.wheat-steel', 'static_friction')
    E = value('interactions.wheat-steel', 'rolling_friction')
    A = value('interactions.wheat-wheat', 'static_friction')
    B = value('interactions.wheat-wheat', 'rolling_friction')
    G = value('materials.wheat', 'shear_modulus')
    r = res["results"]
    samples = [float(s["aor_deg"]) for s in csv.DictReader(open(os.path.join(run, "aor.csv"))) if s["ok"] == "1"]
    n = len(samples); m = sum(samples) / n
    sd = math.sqrt(sum((x - m) ** 2 for x in samples) / (n - 1)) if n > 1 else float("nan")
    h = T975.get(n - 1, 2.0) * sd / math.sqrt(n) if n > 1 else float("nan")
    tilted = abs(angle - 45) < 1e-9
    edem = t8.get((round(D, 2), round(E, 2))) if tilted else t7.get((round(A, 2), round(B, 2)))
    # the mean over EDEM's runs at the point, and the range of every drum column of those runs
    ecols = [float(e[f"rep{k}_deg"]) for e in edem for k in range(1, 5)] if edem else []
    edem_mean = sum(float(e["average_deg"]) for e in edem) / len(edem) if edem else None
    rows.append({"plate_angle_deg": angle, "A": A, "B": B, "D": D, "E": E, "G_Pa": G, "granum_aor_deg": round(m, 2), "granum_ci95_lo": round(m - h, 2),
                 "granum_ci95_hi": round(m + h, 2), "samples": n, "steady_at_s": round(r.get("aor.steady_at_s", float("nan")), 2),
                 "edem_aor_deg": round(edem_mean, 2) if edem else None, "edem_runs": len(edem) if edem else 0,
                 "edem_min_deg": min(ecols) if ecols else None, "edem_max_deg": max(ecols) if ecols else None,
                 "difference_deg": round(m - edem_mean, 2) if edem else None,
                 "simulated_s": round(res["simulated_time_s"] - res["warm_start"]["bed_time_s"], 3),
                 "wall_s": round(res["wall_time_s"]), "threads": res["provenance"]["threads"],
                 # a run resumed from a checkpoint times only its last part: the wall time of the whole is unknown
                 "restarted": "restarted_from" in res,
                 "commit": res["provenance"]["git_commit"], "run": os.path.basename(os.path.normpath(run))})
given = {r["run"]: r for r in rows}
rows = [given.pop(r["run"], r) for r in previous] + list(given.values())
with open(csv_path, "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys())); w.writeheader(); w.writerows(rows)
lines = ["| drum | A | B | D | E | wheat G (Pa) | Granum AOR (°), 95 % interval of its 4 pictures | EDEM (°), Table 7 at 90°, 8 at 45°: mean [range of its drums] | Granum − EDEM (°) | steady after (s) | simulated (s) | wall (s, threads) |",
         "|---|---|---|---|---|---|---|---|---|---|---|---|"]
for r in rows:
    e = f"{r['edem_aor_deg']:.2f} [{r['edem_min_deg']:.2f}–{r['edem_max_deg']:.2f}]" if r["edem_aor_deg"] is not None else "not a CCD point"
    d = f"{r['difference_deg']:+.2f}" if r["difference_deg"] is not None else "–"
    lines.append(f"| {r['plate_angle_deg']:.0f}° | {r['A']:.2f} | {r['B']:.2f} | {r['D']:.2f} | {r['E']:.2f} | {r['G_Pa']:.3g} | {r['granum_aor_deg']:.2f} ({r['granum_ci95_lo']:.2f}–{r['granum_ci95_hi']:.2f}) | {e} | {d} | {r['steady_at_s']} | {r['simulated_s']} | {r['wall_s']}{'*' if r['restarted'] else ''} ({r['threads']}) |")
lines.append("")
lines.append("\\* resumed from a checkpoint: the wall time of the last part only.")
open(os.path.join(here, "validation.md"), "w").write("\n".join(lines) + "\n")
print("\n".join(lines))
