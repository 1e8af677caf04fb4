#!/usr/bin/env python3
"""Summary of a moist_wheat run folder: OUT/runs.csv from the runs' results.json, OUT/summary.md and
OUT/aor_vs_tension.svg.

    python3 examples/moist_wheat/summarise.py OUT_DIR "0 0.01 0.02" "20240501 1 2 3 4"

Means over seeds with their 95 % t interval; each level against the dry one (the first level) with a Welch interval.
Plain Python."""
import csv
import json
import math
import os
import statistics as st
import sys

# two-sided 95 % Student t quantiles by degrees of freedom (fractional df: the next lower integer, conservative)
T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306, 9: 2.262, 10: 2.228,
       12: 2.179, 15: 2.131, 20: 2.086, 30: 2.042}


def t95(df):
    keys = [k for k in sorted(T95) if k <= max(1, math.floor(df))]
    return T95[keys[-1]]


def main():
    out, levels, seeds = sys.argv[1], sys.argv[2].split(), sys.argv[3].split()
    rows = []
    for g in levels:
        for s in seeds:
            p = os.path.join(out, f"g{g}_{s}", "results.json")
            if not os.path.exists(p):
                print(f"surface tension {g}, seed {s}: no results.json")
                continue
            r = json.load(open(p))
            res = r.get("results", {})
            rows.append({"surface_tension": g, "seed": s, "aor_deg": res.get("aor.aor_mean_deg"),
                         "valid_samples": int(res.get("aor.samples", 0) - res.get("aor.samples_invalid", 0)),
                         "contacts": r.get("contacts"), "wall_s": round(r.get("wall_time_s", 0), 1),
                         "commit": r.get("provenance", {}).get("git_commit", "")})
    with open(os.path.join(out, "runs.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    by = {g: [float(r["aor_deg"]) for r in rows if r["surface_tension"] == g and r["aor_deg"] is not None] for g in levels}
    lines = ["| surface tension (N/m) | runs | AOR (deg) | 95 % interval | vs dry (deg) | 95 % interval |",
             "|---|---|---|---|---|---|"]
    dry = by[levels[0]]
    stats = []
    for g in levels:
        x = by[g]
        n = len(x)
        m = st.mean(x)
        half = t95(n - 1) * st.stdev(x) / math.sqrt(n) if n > 1 else float("nan")
        cell = ""
        if g != levels[0] and n > 1 and len(dry) > 1:
            va, vb = st.variance(x) / n, st.variance(dry) / len(dry)
            df = (va + vb) ** 2 / (va * va / (n - 1) + vb * vb / (len(dry) - 1))
            d, h = m - st.mean(dry), t95(df) * math.sqrt(va + vb)
            cell = f"{d:+.2f} | {d - h:+.2f} to {d + h:+.2f}"
        else:
            cell = " | "
        lines.append(f"| {g} | {n} | {m:.2f} | {m - half:.2f}–{m + half:.2f} | {cell} |")
        stats.append((float(g), m, half))
    commit = rows[0]["commit"]
    text = "\n".join(lines) + f"\n\nCommit {commit}; seeds {' '.join(seeds)}.\n"
    open(os.path.join(out, "summary.md"), "w").write(text)
    print(text)
    # picture: AOR with its interval against the surface tension
    W, H, L, B = 480, 320, 60, 50
    gx = [s[0] for s in stats]
    lo = 5 * math.floor((min(s[1] - (s[2] if s[2] == s[2] else 0) for s in stats) - 1) / 5)
    hi = 5 * math.ceil((max(s[1] + (s[2] if s[2] == s[2] else 0) for s in stats) + 1) / 5)
    xmax = max(gx) if max(gx) > 0 else 1
    X = lambda v: L + (W - L - 20) * v / xmax
    Y = lambda v: H - B - (H - B - 20) * (v - lo) / (hi - lo)
    svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
           f'<line x1="{L}" y1="{H - B}" x2="{W - 20}" y2="{H - B}" stroke="black"/>',
           f'<line x1="{L}" y1="20" x2="{L}" y2="{H - B}" stroke="black"/>',
           f'<text x="{(W + L) / 2}" y="{H - 12}" text-anchor="middle">surface tension of the bridges (N/m)</text>',
           f'<text x="14" y="{(H - B) / 2}" transform="rotate(-90 14 {(H - B) / 2})" text-anchor="middle">AOR (deg)</text>']
    for v in range(int(lo), int(hi) + 1, 5):
        svg.append(f'<text x="{L - 6}" y="{Y(v) + 4}" text-anchor="end">{v:.0f}</text>')
    for g, m, h in stats:
        svg.append(f'<text x="{X(g)}" y="{H - B + 16}" text-anchor="middle">{g:g}</text>')
        if h == h:
            svg.append(f'<line x1="{X(g)}" y1="{Y(m - h)}" x2="{X(g)}" y2="{Y(m + h)}" stroke="#1f77b4" stroke-width="2"/>')
        svg.append(f'<circle cx="{X(g)}" cy="{Y(m)}" r="4" fill="#1f77b4"/>')
    svg.append("</svg>")
    open(os.path.join(out, "aor_vs_tension.svg"), "w").write("\n".join(svg))


if __name__ == "__main__":
    main()
