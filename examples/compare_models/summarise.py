#!/usr/bin/env python3
"""Summary of a compare_models run folder from its runs.csv (written by compare.sh from the runs' results.json):
OUT/summary.md, OUT/summary.csv and OUT/compare.svg (bar charts with value axes).

    python3 examples/compare_models/summarise.py OUT_DIR ["hertz_cdt hertz_epsd ..."]

The optional second argument lists the models that were run: one without a row in runs.csv is reported as failed.

Means over seeds come with their 95 % t interval (n - 1 degrees of freedom); differences between two models with
a Welch interval (each model's own run-to-run variance, no pairing by seed: the pours of two contact laws part
after the first contacts). Plain Python, no SciPy."""
import csv
import math
import os
import statistics as st
import sys

LABEL = {"hertz_cdt": "Hertz-Mindlin + CDT", "hertz_epsd": "Hertz-Mindlin + EPSD",
         "linear_cdt": "linear + CDT", "linear_epsd": "linear + EPSD",
         "hertz_cdt_liggghts": "Hertz-Mindlin + CDT, relative spin (LIGGGHTS)",
         "hertz_cdt_radius": "Hertz-Mindlin + CDT, lever = sphere radius"}
# Two short lines under each bar of the picture.
BAR_LABEL = {"hertz_cdt_liggghts": ("HM CDT", "rel. spin"), "hertz_cdt_radius": ("HM CDT", "lever r")}
COLOUR = {"hertz_cdt": "#1f77b4", "hertz_epsd": "#6baed6", "linear_cdt": "#d62728", "linear_epsd": "#fc9272",
          "hertz_cdt_liggghts": "#2ca02c", "hertz_cdt_radius": "#98df8a"}
# Differences worth reading: the rolling law at each normal law, the normal law at each rolling law.
CONTRASTS = [("hertz_cdt", "hertz_epsd"), ("linear_cdt", "linear_epsd"),
             ("hertz_cdt", "linear_cdt"), ("hertz_epsd", "linear_epsd"),
             # the readings of the rolling law (docs/physics.md §2.3, §2.5)
             ("hertz_cdt", "hertz_cdt_liggghts"), ("hertz_cdt", "hertz_cdt_radius"), ("hertz_epsd", "hertz_cdt_liggghts")]


def t_cdf(t, df):
    """Student t CDF by Simpson's rule on the density (accurate to ~1e-9 for the df used here)."""
    if t < 0:
        return 1 - t_cdf(-t, df)
    c = math.exp(math.lgamma((df + 1) / 2) - math.lgamma(df / 2)) / math.sqrt(df * math.pi)
    pdf = lambda x: c * (1 + x * x / df) ** (-(df + 1) / 2)
    n = 2000
    h = t / n
    s = pdf(0) + pdf(t) + sum((4 if i % 2 else 2) * pdf(i * h) for i in range(1, n))
    return 0.5 + s * h / 3


def t_quantile(p, df):
    """t with P(T < t) = p, by bisection."""
    lo, hi = 0.0, 1000.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if t_cdf(mid, df) < p:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def mean_interval(v):
    """Mean and half-width of its 95 % interval over the runs (NaN with one run)."""
    if len(v) < 2:
        return st.mean(v), math.nan
    return st.mean(v), t_quantile(0.975, len(v) - 1) * st.stdev(v) / math.sqrt(len(v))


def welch(a, b):
    """mean(b) - mean(a) and the half-width of its 95 % Welch interval."""
    va, vb = st.variance(a) / len(a), st.variance(b) / len(b)
    df = (va + vb) ** 2 / (va ** 2 / (len(a) - 1) + vb ** 2 / (len(b) - 1))
    return st.mean(b) - st.mean(a), t_quantile(0.975, df) * math.sqrt(va + vb), df


def read_runs(out):
    with open(os.path.join(out, "runs.csv")) as f:
        return [dict(r) for r in csv.DictReader(f)]


def summarise(runs, models):
    summ = []
    for m in models:
        rows = [r for r in runs if r["model"] == m]
        if not rows:
            summ.append(dict(model=m, n=0))
            continue
        num = lambda k: [float(r[k]) for r in rows]
        sd = lambda v: st.stdev(v) if len(v) > 1 else math.nan
        a, c = num("aor_mean_deg"), num("coordination_number_mean")
        aor, half = mean_interval(a)
        summ.append(dict(model=m, n=len(rows), aor=aor, aor_sd=sd(a), aor_ci=half, pic_sd=st.mean(num("aor_sd_deg")),
                         cn=st.mean(c), cn_sd=sd(c), wall=st.mean(num("wall_time_s")), steps=rows[0]["steps"],
                         dt=float(rows[0]["dt_s"]), aor_values=a))
    return summ


def write_tables(out, summ, seeds):
    with open(os.path.join(out, "summary.csv"), "w") as f:
        f.write("model,runs,aor_deg,aor_run_to_run_sd_deg,aor_ci95_low_deg,aor_ci95_high_deg,aor_picture_sd_deg,"
                "coordination_number,coordination_number_sd,wall_time_per_run_s,steps,dt_s\n")
        for x in (x for x in summ if x["n"]):
            f.write(f"{x['model']},{x['n']},{x['aor']:.2f},{x['aor_sd']:.2f},{x['aor'] - x['aor_ci']:.2f},"
                    f"{x['aor'] + x['aor_ci']:.2f},{x['pic_sd']:.2f},{x['cn']:.3f},{x['cn_sd']:.3f},{x['wall']:.1f},"
                    f"{x['steps']},{x['dt']:.4g}\n")
    md = [f"Seeds {' '.join(seeds)}; AOR 95 % interval: t interval of the mean over the {len(seeds)} seeds.", "",
          "| model | runs | AOR (deg), mean ± run-to-run sd | AOR 95 % interval (deg) | coordination number | "
          "wall time per run (s) | steps |",
          "|---|---|---|---|---|---|---|"]
    for x in summ:
        if not x["n"]:
            md.append(f"| {LABEL.get(x['model'], x['model'])} | 0 | (failed) | | | | |")
            continue
        md.append(f"| {LABEL.get(x['model'], x['model'])} | {x['n']} | {x['aor']:.2f} ± {x['aor_sd']:.2f} | "
                  f"{x['aor'] - x['aor_ci']:.2f} – {x['aor'] + x['aor_ci']:.2f} | {x['cn']:.2f} ± {x['cn_sd']:.2f} | "
                  f"{x['wall']:.1f} | {x['steps']} |")
    by = {x["model"]: x for x in summ if x["n"]}
    md += ["", "| change | AOR difference (deg) | 95 % interval (Welch) |", "|---|---|---|"]
    # a model of one's own (compare.sh EXTRA_MODEL) is compared with the paper's model
    extra = [("hertz_cdt", m) for m in by if m not in LABEL]
    for a, b in CONTRASTS + extra:
        if a in by and b in by and by[a]["n"] > 1 and by[b]["n"] > 1:
            d, h, _ = welch(by[a]["aor_values"], by[b]["aor_values"])
            md.append(f"| {LABEL.get(a, a)} → {LABEL.get(b, b)} | {d:+.2f} | {d - h:+.2f} to {d + h:+.2f} |")
    with open(os.path.join(out, "summary.md"), "w") as f:
        f.write("\n".join(md) + "\n")
    return md


def nice_step(span, n=5):
    raw = span / n
    mag = 10 ** math.floor(math.log10(raw))
    return next(m * mag for m in (1, 2, 2.5, 5, 10) if m * mag >= raw)


def write_svg(out, summ, seeds):
    """Three bar panels, each with a value axis (ticks from 0 to past the tallest bar end), a label and the model
    under each bar."""
    summ = [x for x in summ if x["n"]]
    if not summ:
        return
    panels = [("angle of repose (deg)", "aor", "aor_ci"), ("coordination number", "cn", "cn_sd"),
              ("wall time per run (s, 1 thread)", "wall", None)]
    W, H, pw, top, base, left = 960, 400, 250, 60, 310, 60
    svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
           f'<rect width="{W}" height="{H}" fill="white"/>',
           f'<text x="{W / 2}" y="20" text-anchor="middle" font-size="14">Demo drum (60 x 16 mm, 250 seeds, 12 rpm): '
           f'{len(seeds)} seeds per model</text>',
           f'<text x="{W / 2}" y="38" text-anchor="middle" font-size="11" fill="#555">error bars: AOR 95 % interval of '
           f'the mean over seeds; coordination number ± run-to-run sd</text>']
    for k, (title, key, err) in enumerate(panels):
        x0 = left + k * (pw + left)
        e = lambda x: x[err] if err and not math.isnan(x[err]) else 0
        hi = max(x[key] + e(x) for x in summ) * 1.08
        step = nice_step(hi)
        vmax = math.ceil(hi / step) * step
        scale = (base - top) / vmax
        svg.append(f'<g class="value-axis">')
        i = 0
        while i * step <= vmax + 1e-9 * step:
            v, y = i * step, base - i * step * scale
            svg.append(f'<line x1="{x0}" y1="{y:.1f}" x2="{x0 + pw}" y2="{y:.1f}" stroke="#dddddd"/>')
            svg.append(f'<line x1="{x0 - 5}" y1="{y:.1f}" x2="{x0}" y2="{y:.1f}" stroke="black"/>')
            svg.append(f'<text x="{x0 - 8}" y="{y + 4:.1f}" text-anchor="end" font-size="11">{v:g}</text>')
            i += 1
        svg.append(f'<line x1="{x0}" y1="{top}" x2="{x0}" y2="{base}" stroke="black"/>')
        svg.append(f'<text x="{x0 - 40}" y="{(top + base) / 2}" text-anchor="middle" font-size="12" '
                   f'transform="rotate(-90 {x0 - 40} {(top + base) / 2})">{title}</text>')
        svg.append('</g>')
        svg.append(f'<line x1="{x0}" y1="{base}" x2="{x0 + pw}" y2="{base}" stroke="black"/>')
        bw = pw / len(summ)
        for i, x in enumerate(summ):
            v = x[key]
            h = v * scale
            bx = x0 + i * bw + 0.15 * bw
            cx = bx + 0.35 * bw
            svg.append(f'<rect x="{bx:.1f}" y="{base - h:.1f}" width="{0.7 * bw:.1f}" height="{h:.1f}" '
                       f'fill="{COLOUR.get(x["model"], "grey")}"/>')
            if e(x):
                d = e(x) * scale
                for y1, y2, x1, x2 in ((base - h - d, base - h + d, cx, cx), (base - h - d, base - h - d, cx - 5, cx + 5),
                                       (base - h + d, base - h + d, cx - 5, cx + 5)):
                    svg.append(f'<line x1="{x1:.1f}" y1="{y1:.1f}" x2="{x2:.1f}" y2="{y2:.1f}" stroke="black"/>')
            svg.append(f'<text x="{cx:.1f}" y="{base - h - e(x) * scale - 4:.1f}" text-anchor="middle" '
                       f'font-size="11">{v:.1f}</text>')
            name = LABEL.get(x["model"], x["model"]).replace("Hertz-Mindlin", "HM")
            line1, line2 = BAR_LABEL.get(x["model"], (name.split(" + ")[0], name.split(" + ")[-1]))
            svg.append(f'<text x="{cx:.1f}" y="{base + 16}" text-anchor="middle" font-size="11">{line1}</text>')
            svg.append(f'<text x="{cx:.1f}" y="{base + 30}" text-anchor="middle" font-size="11">{line2}</text>')
    svg.append(f'<text x="{W / 2}" y="{H - 14}" text-anchor="middle" font-size="11" fill="#555">paper target (full-scale '
               f'drum, vertical): 36.17 deg; the demo is not expected to match it</text>')
    svg.append("</svg>")
    with open(os.path.join(out, "compare.svg"), "w") as f:
        f.write("\n".join(svg) + "\n")


def main():
    out = sys.argv[1]
    runs = read_runs(out)
    seeds = list(dict.fromkeys(r["seed"] for r in runs))
    models = sys.argv[2].split() if len(sys.argv) > 2 else list(dict.fromkeys(r["model"] for r in runs))
    summ = summarise(runs, models)
    md = write_tables(out, summ, seeds)
    write_svg(out, summ, seeds)
    print("\n".join(md))
    print(f"\nper run: {out}/runs.csv; total wall time of the runs {sum(float(r['wall_time_s']) for r in runs):.0f} s")
    print(f"picture: {out}/compare.svg")


if __name__ == "__main__":
    main()
