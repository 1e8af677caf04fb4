#!/usr/bin/env python3
"""How long a warm-started run needs to forget the bed it started from.

For each bed (one per seed, poured at the scenario's own friction) and each new wheat-wheat static friction, a run
starts from the bed with no settling and probes the AOR every probe_interval (observers.aor.steady = true writes
the series to aor_probes.csv). Single probes scatter by several degrees, so the relaxation is fitted: a least-squares
exponential AOR(t) = L + (A0 - L) exp(-t / tau) (tau on a grid, L and A0 linear), per run and over the mean series
of all beds at one friction (the ensemble). The forgetting time is 3 tau (95 % of the jump forgotten). A second,
model-free number: the first probe time after which the running mean over `--window` seconds stays within `--tol`
degrees of the last `--tail` seconds' mean (empty when the scatter never allows it). Writes forget_time.csv (one row
per run and one per friction's ensemble), forget_time.svg (the series, one colour per friction) and prints the
largest 3 tau.

  forget_time.py GRANUM SCENARIO OUTDIR [--seeds 1,2,3] [--mu 0.05,0.5] [--duration 3.0] [--probe 0.05]
                 [--window 0.5] [--tail 1.0] [--tol 1.5] [--bed-duration S] [--threads 2] [--set key=value]...
"""
import argparse, csv, json, math, os, subprocess, sys

ap = argparse.ArgumentParser()
ap.add_argument("granum"); ap.add_argument("scenario"); ap.add_argument("out")
ap.add_argument("--seeds", default="1,2,3"); ap.add_argument("--mu", default="0.05,0.5")
ap.add_argument("--duration", type=float, default=3.0); ap.add_argument("--probe", type=float, default=0.05)
ap.add_argument("--window", type=float, default=0.5); ap.add_argument("--tail", type=float, default=1.0)
ap.add_argument("--tol", type=float, default=1.5); ap.add_argument("--bed-duration", type=float, default=None)
ap.add_argument("--threads", default="2"); ap.add_argument("--set", action="append", default=[])
ap.add_argument("--bed", default=None, help="use this bed for every run instead of pouring one per seed")
a = ap.parse_args()
os.makedirs(a.out, exist_ok=True)
sets = sum((["--set", s] for s in a.set), [])

def run(args, log):
    with open(log, "w") as f:
        if subprocess.run([a.granum, "run"] + args + ["--threads", a.threads, "--force"] + sets, stdout=f,
                          stderr=subprocess.STDOUT).returncode != 0:
            sys.exit(f"forget_time: run failed, see {log}")

def relax_fit(pts):
    """Least squares of v = L + (A0 - L) exp(-t / tau) with L = the mean of the last --tail seconds (the level the
    run forgets towards; fitting it too lets a small jump in large scatter run off to any tau): for each tau on a
    grid up to half the run, A0 by linear least squares."""
    t_end = pts[-1][0]
    tail = [v for t, v in pts if t >= t_end - a.tail]
    L = sum(tail) / len(tail)
    best = None
    k = 0
    while True:
        tau = 0.01 * 1.03 ** k
        k += 1
        if tau > 0.5 * t_end: break
        e = [math.exp(-t / tau) for t, _ in pts]
        s22 = sum(x * x for x in e)
        A0 = L + sum(x * (v - L) for x, (_, v) in zip(e, pts)) / s22
        sse = sum((v - (L + (A0 - L) * x)) ** 2 for x, (_, v) in zip(e, pts))
        if best is None or sse < best[0]: best = (sse, tau, L, A0)
    return best[1], best[2], best[3]

rows, series = [], []
seeds = [s for s in a.seeds.split(",")] if not a.bed else ["bed"]
for seed in seeds:
    if a.bed:
        bed = os.path.abspath(a.bed)
    else:
        bd = os.path.join(a.out, f"bed_{seed}")
        bed = os.path.join(bd, "bed.gck")
        if not os.path.exists(bed):
            extra = ["--set", f"simulation.duration={a.bed_duration}"] if a.bed_duration else []
            run([a.scenario, "--output", bd, "--set", "start.save_bed=true", "--set", f"simulation.seed={seed}"] + extra,
                bd + ".log")
    for mu in a.mu.split(","):
        rd = os.path.join(a.out, f"run_{seed}_mu{mu}")
        if not os.path.exists(os.path.join(rd, "results.json")):
            run([a.scenario, "--bed", bed, "--output", rd, "--set", "start.settle=0.0",
                 "--set", f"simulation.duration={a.duration}", "--set", "observers.aor.steady=true",
                 "--set", f"observers.aor.probe_interval={a.probe}", "--set", "observers.aor.steady_tolerance=1e-9",
                 "--set", f'interactions."wheat-wheat".static_friction={mu}'], rd + ".log")
        pts = [(float(r["run_time_s"]), float(r["aor_deg"])) for r in csv.DictReader(open(os.path.join(rd, "aor_probes.csv")))]
        pts = [(t, v) for t, v in pts if math.isfinite(v)]
        t_end = pts[-1][0]
        tail = [v for t, v in pts if t >= t_end - a.tail]
        level = sum(tail) / len(tail)
        def running(t0):
            w = [v for t, v in pts if t0 - a.window <= t <= t0]
            return sum(w) / len(w)
        starts = [t for t, _ in pts if t >= a.window]
        forget = None
        for i, t in enumerate(starts):
            if all(abs(running(u) - level) <= a.tol for u in starts[i:]):
                forget = t - a.window  # the window that first stays at the level begins here
                break
        tau, L, A0 = relax_fit(pts)
        rows.append({"bed": seed, "mu": mu, "level_deg": round(level, 3), "first_probe_deg": round(pts[0][1], 3),
                     "fit_level_deg": round(L, 3), "fit_start_deg": round(A0, 3), "tau_s": round(tau, 3),
                     "forget_3tau_s": round(3 * tau, 3),
                     "stays_within_tol_s": None if forget is None else round(max(0.0, forget), 3),
                     "probes": len(pts), "run": os.path.relpath(rd, a.out)})
        series.append((mu, seed, pts))

# The ensemble per friction: the mean series over the beds (probes at the same times), fitted the same way.
for mu in sorted(set(m for m, _, _ in series), key=float):
    runs = [p for m, _, p in series if m == mu]
    n = min(len(p) for p in runs)
    mean = [(runs[0][i][0], sum(p[i][1] for p in runs) / len(runs)) for i in range(n)]
    tau, L, A0 = relax_fit(mean)
    rows.append({"bed": f"mean of {len(runs)}", "mu": mu, "level_deg": None, "first_probe_deg": round(mean[0][1], 3),
                 "fit_level_deg": round(L, 3), "fit_start_deg": round(A0, 3), "tau_s": round(tau, 3),
                 "forget_3tau_s": round(3 * tau, 3), "stays_within_tol_s": None, "probes": n, "run": ""})

with open(os.path.join(a.out, "forget_time.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
    w.writeheader(); w.writerows(rows)

# The series as an SVG line plot: time (s) across, AOR (deg) up, one colour per friction.
W, H, m = 720, 420, 60
ts = [t for _, _, p in series for t, _ in p]; vs = [v for _, _, p in series for _, v in p]
t0, t1, v0, v1 = 0.0, max(ts), math.floor(min(vs) / 5) * 5, math.ceil(max(vs) / 5) * 5
X = lambda t: m + (t - t0) / (t1 - t0) * (W - 2 * m)
Y = lambda v: H - m - (v - v0) / (v1 - v0) * (H - 2 * m)
colours = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e"]
mus = sorted(set(mu for mu, _, _ in series), key=float)
svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
       f'<rect width="{W}" height="{H}" fill="white"/>',
       f'<line x1="{m}" y1="{H-m}" x2="{W-m}" y2="{H-m}" stroke="black"/><line x1="{m}" y1="{m}" x2="{m}" y2="{H-m}" stroke="black"/>']
for k in range(6):
    t = t0 + k * (t1 - t0) / 5; v = v0 + k * (v1 - v0) / 5
    svg.append(f'<text x="{X(t):.1f}" y="{H-m+18}" text-anchor="middle">{t:.1f}</text>')
    svg.append(f'<text x="{m-8}" y="{Y(v)+4:.1f}" text-anchor="end">{v:.0f}</text>')
svg.append(f'<text x="{W/2}" y="{H-15}" text-anchor="middle">time since the warm start (s)</text>')
svg.append(f'<text x="15" y="{H/2}" transform="rotate(-90 15 {H/2})" text-anchor="middle">AOR probe (deg)</text>')
for mu, seed, pts in series:
    c = colours[mus.index(mu) % len(colours)]
    d = " ".join(f"{'M' if i == 0 else 'L'}{X(t):.1f},{Y(v):.1f}" for i, (t, v) in enumerate(pts))
    svg.append(f'<path d="{d}" fill="none" stroke="{c}" stroke-width="1.2" opacity="0.8"/>')
for i, mu in enumerate(mus):
    c = colours[i % len(colours)]
    svg.append(f'<line x1="{W-m-150}" y1="{m+10+18*i}" x2="{W-m-125}" y2="{m+10+18*i}" stroke="{c}" stroke-width="2"/>'
               f'<text x="{W-m-118}" y="{m+14+18*i}">wheat-wheat friction {mu}</text>')
svg.append(f'<text x="{m}" y="{m-20}">{os.path.basename(a.scenario)}: warm starts from beds poured at the scenario\'s own friction</text>')
svg.append("</svg>")
open(os.path.join(a.out, "forget_time.svg"), "w").write("\n".join(svg) + "\n")
for r in rows:
    print(f"bed {r['bed']}, friction {r['mu']}: {r['fit_start_deg']:.1f} -> {r['fit_level_deg']:.1f} deg, tau "
          f"{r['tau_s']:.3f} s, 3 tau {r['forget_3tau_s']:.2f} s, stays within {a.tol} deg after "
          f"{r['stays_within_tol_s'] if r['stays_within_tol_s'] is not None else '-'} s")
ens = [r["forget_3tau_s"] for r in rows if str(r["bed"]).startswith("mean")]
print(f"forget_time: largest 3 tau of the ensembles {max(ens):.2f} s; of single runs "
      f"{max(r['forget_3tau_s'] for r in rows if not str(r['bed']).startswith('mean')):.2f} s")
