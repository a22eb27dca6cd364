#!/usr/bin/env python3
"""The project's plotting program (matplotlib): figures from the CSV files the tools write.

    scripts/plots/coco_plots.py quality CSV --out PREFIX
        the paper's Fig. 5 as a curve (bench/quality/quality_curve.py's quality_curve.csv):
        time and replans against Baseline over the prior's measured surface gain share;
        writes PREFIX.png, PREFIX.svg, PREFIX.pdf and prints the crossover (the gain share
        at which MCQA stops costing time) on stdout.

Run it with the project's virtual environment (.venv/bin/python, matplotlib installed by
scripts/setup.sh). Every figure has one fixed colour and marker per method.
"""
import argparse
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

# One colour and marker per method, the same in every figure (colour-blind safe: Okabe-Ito).
METHOD_STYLE = {
    "baseline": ("#000000", "o"),
    "comodel": ("#E69F00", "s"),
    "mcqa": ("#0072B2", "D"),
    "mcqa_comodel": ("#009E73", "^"),
    "lgbu": ("#D55E00", "v"),
    "mcqa_lgbu": ("#CC79A7", "<"),
    "oracle": ("#56B4E9", "*"),
    "human_prior": ("#F0E442", "P"),
    "human_comodel": ("#999999", "X"),
    "human_answers": ("#882255", "h"),
}
METHOD_NAME = {"mcqa": "MCQA", "mcqa_comodel": "MCQA with Co-Model"}
LOCAL_NAME = {"gemma": "Gemma-3-270M", "smollm2": "SmolLM2-135M", "base_rate": "base rate",
              "product": "Gemma x base rate"}


def fnum(s):
    try:
        return float(s)
    except (TypeError, ValueError):
        return math.nan


def save(fig, prefix):
    for ext in ("png", "svg", "pdf"):
        fig.savefig(f"{prefix}.{ext}", dpi=150 if ext == "png" else None, bbox_inches="tight")
        print(f"{prefix}.{ext}", file=sys.stderr)


def crossover(points):
    """The gain share where the paired time difference first turns <= 0, linear between the
    measured points, as text: "0.40", "<= 0.20" (it already pays at the lowest quality
    measured) or "not reached"."""
    pts = sorted((x, y) for x, y in points if not math.isnan(x) and not math.isnan(y))
    if pts and pts[0][1] <= 0:
        return f"<= {pts[0][0]:.2f}"
    for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
        if y0 > 0 >= y1:
            return f"{x0 + (x1 - x0) * y0 / (y0 - y1):.2f}"
    return "not reached"


def quality(args):
    rows = list(csv.DictReader(open(args.csv)))
    if not rows:
        raise SystemExit(f"coco_plots: {args.csv} has no rows")
    layout = rows[0].get("layout", "")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), constrained_layout=True)
    metrics = [("time_vs_baseline_mean_s", "time_vs_baseline_ci_s", "cumulative time vs Baseline [s]"),
               ("replans_vs_baseline_mean", "replans_vs_baseline_ci", "replans vs Baseline")]
    report = []
    for ax, (mkey, ckey, ylabel) in zip(axes, metrics):
        ax.axhline(0.0, color="#444444", lw=0.8)
        for method in ("mcqa", "mcqa_comodel"):
            colour, marker = METHOD_STYLE[method]
            for cal in ("0", "1"):
                pts = [r for r in rows if r["method"] == method and r["calibrated"] == cal]
                stand = sorted((r for r in pts if r["kind"] == "standin"),
                               key=lambda r: fnum(r["surface_gain_share"]))
                label = METHOD_NAME[method] + (", calibrated" if cal == "1" else ", as the paper (uncalibrated)")
                if stand:
                    x = [fnum(r["surface_gain_share"]) for r in stand]
                    y = [fnum(r[mkey]) for r in stand]
                    e = [0.0 if math.isnan(fnum(r[ckey])) else fnum(r[ckey]) for r in stand]
                    ax.errorbar(x, y, yerr=e, color=colour, marker=marker, ms=5, capsize=2,
                                ls="-" if cal == "0" else "--", mfc=colour if cal == "0" else "white",
                                label=label + " (stand-in, reference)")
                    if mkey.startswith("time") and cal == "0":
                        report.append(f"crossover {METHOD_NAME[method]} (uncalibrated): surface gain share "
                                      + crossover(zip(x, y)))
                for r in pts:
                    if r["kind"] != "local":
                        continue
                    x, y, e = fnum(r["surface_gain_share"]), fnum(r[mkey]), fnum(r[ckey])
                    ax.errorbar([x], [y], yerr=[0.0 if math.isnan(e) else e], color=colour,
                                marker="x" if cal == "0" else "+", ms=8, capsize=2, ls="none")
                    if method == "mcqa" and mkey.startswith("time"):
                        ax.annotate(LOCAL_NAME.get(r["prior"], r["prior"]) + (" cal." if cal == "1" else ""),
                                    (x, y), textcoords="offset points", xytext=(4, 4 if cal == "0" else -10),
                                    fontsize=7, color="#333333")
        ax.set_xlabel("prior quality: test-split surface gain share (0 = uniform, 1 = annotators)")
        ax.set_ylabel(ylabel + " (mean, 95% CI)")
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize=7, loc="best")
    n = rows[0].get("n", "")
    fig.suptitle(f"How good must the model be for MCQA to pay? {layout}, n = {n} households per point; "
                 "x markers: local models (+: calibrated)", fontsize=9)
    save(fig, args.out)
    for line in report:
        print(line)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    q = sub.add_parser("quality", help="Fig. 5 as a curve over prior quality")
    q.add_argument("csv")
    q.add_argument("--out", required=True, help="output prefix (PREFIX.png/.svg/.pdf)")
    q.set_defaults(func=quality)
    args = ap.parse_args()
    args.func(args)


if __name__ == "__main__":
    main()
