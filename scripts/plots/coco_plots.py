#!/usr/bin/env python3
"""The project's plotting program (matplotlib): every figure, from the CSV files the tools write.

    coco_plots.py bench DIR [--adversarial] [--out-dir D]
        the paper's Figs. 3 and 4 per layout (and Fig. 6 with --adversarial) from coco_bench's
        DIR/summary.csv and DIR/paired.csv: fig3_time_<layout>, fig4_replans_<layout>,
        fig6_adversarial (.png, .svg, .pdf). coco_bench runs this when it finishes.
    coco_plots.py quality CSV --out PREFIX
        the paper's Fig. 5 as a curve (bench/quality/quality_curve.py's quality_curve.csv):
        time and replans against Baseline over the prior's measured surface gain share;
        prints the crossover (the gain share at which MCQA stops costing time) on stdout.
    coco_plots.py colocation CSV --out PREFIX [--title T]
        the fitted co-location curves (coco_fit_colocation --csv): sim' against the raw
        similarity at surface and room level, with each bin's estimate.
    coco_plots.py living DIR [--out-dir D]
        living in a home (coco_bench --tasks-per-household K's DIR/living.csv): time against
        task index per layout, each method with and without the household memory and the
        Oracle's line: living_time_<layout> (.png, .svg, .pdf).
    coco_plots.py soak DIR --out PREFIX
        the soak test (scripts/soak.sh's DIR/samples.csv, tasks.csv, disk.csv): RSS and open
        file descriptors of every process, belief-update and plan latency (p99 per task) and
        disk use, all against the number of tasks done; flood tasks marked.

    coco_plots.py chaos DIR --out PREFIX
        the chaos soak (scripts/soak.sh --chaos's DIR/tasks.csv, faults.csv, samples.csv): every
        task's wall time against the minute it started, with each SIGKILL (by process), pause,
        full state disk and network phase marked, and each process's RSS below.

Run it with the project's virtual environment (.venv/bin/python; matplotlib is installed by
scripts/setup.sh). One fixed colour and marker per method in every figure (variants of a
method, METHOD@LABEL, keep its colour with a hatch); n on every bar; a method with n < 3 is a
point without an interval; an interval far beyond the others is cut at the axis and its
value written there. Files written go to stderr.
"""
import argparse
import csv
import gzip
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.lines  # noqa: E402,F401
import matplotlib.ticker  # noqa: E402,F401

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


QUIET = False


def save(fig, prefix):
    for ext in ("png", "svg", "pdf"):
        fig.savefig(f"{prefix}.{ext}", dpi=150 if ext == "png" else None, bbox_inches="tight")
        if not QUIET:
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


HATCHES = ["", "//", "..", "xx", "\\\\", "++", "oo"]
DISPLAY = {"baseline": "Baseline", "comodel": "Co-Model", "mcqa": "MCQA",
           "mcqa_comodel": "MCQA with Co-Model", "lgbu": "LGBU", "mcqa_lgbu": "MCQA with LGBU",
           "oracle": "Oracle", "human_prior": "Human prior",
           "human_comodel": "Human prior with annotation Co-Model", "human_answers": "Human answers"}


def style(method, variants):
    """Colour and marker of the method; a variant (METHOD@LABEL) adds its label's hatch, the
    same for every method of that label."""
    base, _, label = method.partition("@")
    colour, marker = METHOD_STYLE.get(base, ("#666666", "o"))
    hatch = HATCHES[1 + variants.index(label) % (len(HATCHES) - 1)] if label in variants else ""
    return colour, marker, hatch


def read_csv(path):
    """Rows of a CSV file, or of its gzip copy PATH.gz (committed data sets are gzipped)."""
    if not os.path.exists(path) and os.path.exists(path + ".gz"):
        with gzip.open(path + ".gz", "rt") as f:
            return list(csv.DictReader(f))
    try:
        with open(path) as f:
            return list(csv.DictReader(f))
    except FileNotFoundError:
        raise SystemExit(f"coco_plots: {path} not found (written by coco_bench)")


def bar_chart(prefix, title, xlabel, bars, zero_line=False, nonnegative=False):
    """Horizontal bars (labels never overlap), one per (label, method, mean, ci, n, reference)."""
    if not bars:
        return
    variants = []
    for _, m, *_ in bars:
        label = m.partition("@")[2]
        if label and label not in variants:
            variants.append(label)
    n_bars = len(bars)
    fig, ax = plt.subplots(figsize=(8.0, 0.42 * n_bars + 1.4), constrained_layout=True)
    means = [b[2] for b in bars]
    scale = max([abs(v) for v in means] + [1e-9])
    # The axis follows the means and the intervals that stay within 1.5x the largest mean;
    # a longer interval is cut at the axis and its half-width written there.
    lo = min([0.0] + [m - min(c, 1.5 * scale) for _, _, m, c, *_ in bars if not math.isnan(c)] + means)
    hi = max([0.0] + [m + min(c, 1.5 * scale) for _, _, m, c, *_ in bars if not math.isnan(c)] + means)
    if nonnegative:  # times and counts: the axis starts at 0
        lo = 0.0
    pad = 0.08 * (hi - lo or 1.0)
    lo, hi = lo - (0.0 if nonnegative else pad), hi + 2.5 * pad
    for i, (label, method, mean, ci, n, ref) in enumerate(bars):
        y = n_bars - 1 - i
        colour, marker, hatch = style(method, variants)
        if n < 3 or math.isnan(ci):
            ax.plot([mean], [y], marker=marker, color=colour, ms=8, ls="none")
        else:
            ax.barh(y, mean, color=colour, alpha=0.85, hatch=hatch, edgecolor="#333333", lw=0.5)
            ax.errorbar([mean], [y], xerr=[[min(ci, mean - lo)], [min(ci, hi - mean)]], color="#222222",
                        capsize=3, lw=1)
            if mean + ci > hi or mean - ci < lo:
                ax.annotate(f"±{ci:.0f}", (hi if mean + ci > hi else lo, y), fontsize=7,
                            ha="right" if mean + ci > hi else "left", va="bottom", color="#aa0000")
        ax.annotate(f"n={n}", (hi, y), fontsize=7, ha="right", va="center", color="#555555",
                    xytext=(-2, -9), textcoords="offset points")
    ax.set_yticks(range(n_bars))
    ax.set_yticklabels([b[0] + (" (ref.)" if b[5] else "") for b in reversed(bars)], fontsize=8)
    ax.set_xlim(lo, hi)
    if zero_line:
        ax.axvline(0.0, color="#444444", lw=0.8)
    ax.set_xlabel(xlabel)
    ax.set_title(title, fontsize=10)
    ax.grid(True, axis="x", alpha=0.3)
    ax.xaxis.set_major_formatter(matplotlib.ticker.FuncFormatter(lambda v, _: f"{v:g}"))
    save(fig, prefix)
    plt.close(fig)


def name_of(method):
    base, _, variant = method.partition("@")
    return DISPLAY.get(base, base) + (f" [{variant}]" if variant else "")


def bench(args):
    summary = read_csv(os.path.join(args.dir, "summary.csv"))
    paired = read_csv(os.path.join(args.dir, "paired.csv"))
    out = args.out_dir or args.dir
    layouts = []
    for r in summary:
        if r["layout"] != "all" and r["layout"] not in layouts:
            layouts.append(r["layout"])
    for l in layouts:
        rows = [r for r in summary if r["layout"] == l]
        bar_chart(os.path.join(out, f"fig3_time_{l}"),
                  f"Cumulative planning + execution time, {l} (mean, 95% CI)", "time [s]",
                  [(name_of(r["method"]), r["method"], fnum(r["time_mean_s"]), fnum(r["time_ci_s"]),
                    int(r["n"]), r["reference"] == "1") for r in rows], nonnegative=True)
        ref = "mcqa_comodel" if any(p["layout"] == l and p["reference"] == "mcqa_comodel" for p in paired) else "baseline"
        prs = [p for p in paired if p["layout"] == l and p["reference"] == ref and p["metric"] == "replans"]
        refs = {r["method"]: r["reference"] == "1" for r in rows}
        bar_chart(os.path.join(out, f"fig4_replans_{l}"),
                  f"Replans vs {name_of(ref)}, {l} (paired mean difference, 95% CI)", "extra replans",
                  [(name_of(p["method"]), p["method"], fnum(p["mean"]), fnum(p["ci"]), int(p["n"]),
                    refs.get(p["method"], False)) for p in prs], zero_line=True)
    if args.adversarial:
        rows = [r for r in summary if r["layout"] == "all"]
        bar_chart(os.path.join(out, "fig6_adversarial"),
                  f"Replans, adversarial placements ({', '.join(layouts)} pooled; mean, 95% CI)", "replans",
                  [(name_of(r["method"]), r["method"], fnum(r["replans_mean"]), fnum(r["replans_ci"]),
                    int(r["n"]), r["reference"] == "1") for r in rows], nonnegative=True)


def living(args):
    """Time against task index per layout: each method with memory (solid) and without
    (dashed), the Oracle's line, mean and 95 % CI over households (living.csv)."""
    rows = [r for r in read_csv(os.path.join(args.dir, "living.csv")) if r["tasks"].isdigit()]
    out = args.out_dir or args.dir
    layouts = []
    for r in rows:
        if r["layout"] not in layouts:
            layouts.append(r["layout"])
    for l in layouts:
        fig, ax = plt.subplots(figsize=(7.5, 4.5), constrained_layout=True)
        methods = []
        for r in rows:
            if r["layout"] == l and r["method"] not in methods:
                methods.append(r["method"])
        for m in methods:
            colour, marker, _ = style(m, [])
            for mem, ls in (("0", "--"), ("1", "-")):
                pts = sorted((int(r["tasks"]), fnum(r["time_mean_s"]), fnum(r["time_ci_s"]))
                             for r in rows if r["layout"] == l and r["method"] == m and r["memory"] == mem)
                if not pts or (m == "oracle" and mem == "1"):
                    continue
                x = [p[0] for p in pts]
                y = [p[1] for p in pts]
                ci = [0.0 if math.isnan(p[2]) else p[2] for p in pts]
                label = name_of(m) + ("" if m == "oracle" else (" with memory" if mem == "1" else " without memory"))
                ax.plot(x, y, ls, color=colour, marker=marker, ms=5, label=label)
                ax.fill_between(x, [a - b for a, b in zip(y, ci)], [a + b for a, b in zip(y, ci)],
                                color=colour, alpha=0.12 if mem == "1" else 0.06, lw=0)
        ax.set(title=f"Living in a home, {l}: time per task (mean, 95% CI over households)",
               xlabel="task in the household's sequence", ylabel="planning + execution time [s]")
        ax.set_ylim(bottom=0)
        ax.xaxis.set_major_locator(matplotlib.ticker.MaxNLocator(integer=True))
        ax.legend(fontsize=8)
        save(fig, os.path.join(out, f"living_time_{l}"))
        plt.close(fig)


def colocation(args):
    rows = read_csv(args.csv)
    fig, ax = plt.subplots(figsize=(7.5, 4.5), constrained_layout=True)
    for level, colour, marker in [("surface", "#0072B2", "o"), ("room", "#D55E00", "s")]:
        bins = [r for r in rows if r["kind"] == "bin"]
        fit = [r for r in rows if r["kind"] == "fit"]
        ax.plot([fnum(r["raw"]) for r in bins], [fnum(r[level]) for r in bins], marker=marker, ls="none",
                color=colour, alpha=0.45, ms=4, label=f"{level}: bin estimate")
        ax.plot([fnum(r["raw"]) for r in fit], [fnum(r[level]) for r in fit], color=colour, lw=2,
                label=f"{level}: fitted sim'")
    ax.axhline(0.0, color="#444444", lw=0.8)
    ax.set_xlabel("raw similarity")
    ax.set_ylabel("sim' (share of co-location beyond chance)")
    ax.set_title(args.title or os.path.basename(args.csv), fontsize=10)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, args.out)


LOCAL_MARKER = {"gemma": "X", "smollm2": "P", "base_rate": "s", "product": "*"}


def quality(args):
    rows = list(csv.DictReader(open(args.csv)))
    if not rows:
        raise SystemExit(f"coco_plots: {args.csv} has no rows")
    layout = rows[0].get("layout", "")
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.6), constrained_layout=True)
    metrics = [("time_vs_baseline_mean_s", "time_vs_baseline_ci_s", "cumulative time vs Baseline [s]"),
               ("replans_vs_baseline_mean", "replans_vs_baseline_ci", "replans vs Baseline")]
    report = []
    handles = {}
    for ax, (mkey, ckey, ylabel) in zip(axes, metrics):
        ax.axhline(0.0, color="#444444", lw=0.8)
        for k, method in enumerate(("mcqa", "mcqa_comodel")):
            colour, marker = METHOD_STYLE[method]
            for cal in ("0", "1"):
                # Series side by side at each x (a small offset), so intervals do not overlap.
                dx = 0.006 * (2 * k + int(cal) - 1.5)
                pts = [r for r in rows if r["method"] == method and r["calibrated"] == cal]
                stand = sorted((r for r in pts if r["kind"] == "standin"),
                               key=lambda r: fnum(r["surface_gain_share"]))
                label = METHOD_NAME[method] + (", calibrated" if cal == "1" else ", as the paper (uncalibrated)")
                if stand:
                    x = [fnum(r["surface_gain_share"]) for r in stand]
                    y = [fnum(r[mkey]) for r in stand]
                    e = [0.0 if math.isnan(fnum(r[ckey])) else fnum(r[ckey]) for r in stand]
                    h = ax.errorbar([v + dx for v in x], y, yerr=e, color=colour, marker=marker, ms=5,
                                    capsize=2, ls="-" if cal == "0" else "--",
                                    mfc=colour if cal == "0" else "white")
                    handles.setdefault(label + " (stand-in, reference)", h)
                    if mkey.startswith("time") and cal == "0":
                        report.append(f"crossover {METHOD_NAME[method]} (uncalibrated): surface gain share "
                                      + crossover(zip(x, y)))
                for r in pts:
                    if r["kind"] != "local":
                        continue
                    x, y, e = fnum(r["surface_gain_share"]), fnum(r[mkey]), fnum(r[ckey])
                    lm = LOCAL_MARKER.get(r["prior"], "o")
                    ax.errorbar([x + dx], [y], yerr=[0.0 if math.isnan(e) else e], color=colour, marker=lm,
                                ms=7, capsize=2, ls="none", mfc=colour if cal == "0" else "white")
                    key = LOCAL_NAME.get(r["prior"], r["prior"]) + " (local model; hollow: calibrated)"
                    if key not in handles:
                        handles[key] = matplotlib.lines.Line2D([], [], color="#333333", marker=lm, ls="none", ms=7)
        ax.set_xlabel("prior quality: test-split surface gain share (0 = uniform, 1 = annotators)")
        ax.set_ylabel(ylabel + " (mean, 95% CI)")
        ax.grid(True, alpha=0.3)
    fig.legend(list(handles.values()), list(handles.keys()), loc="outside lower center", ncol=2, fontsize=7)
    n = rows[0].get("n", "")
    fig.suptitle(f"How good must the model be for MCQA to pay? {layout}, n = {n} households per point",
                 fontsize=10)
    save(fig, args.out)
    for line in report:
        print(line)


def soak(args):
    samples = read_csv(os.path.join(args.dir, "samples.csv"))
    tasks = read_csv(os.path.join(args.dir, "tasks.csv"))
    disk = read_csv(os.path.join(args.dir, "disk.csv"))
    fig, axes = plt.subplots(2, 2, figsize=(12, 8))
    procs = sorted({r["process"] for r in samples})
    for name in procs:
        rows = [r for r in samples if r["process"] == name]
        x = [int(r["tasks_done"]) for r in rows]
        axes[0][0].plot(x, [int(r["rss_kb"]) / 1024.0 for r in rows], label=name)
        axes[0][1].plot(x, [int(r["fds"]) for r in rows], label=name)
    axes[0][0].set(title="resident memory", xlabel="tasks done", ylabel="RSS [MiB]", yscale="log")
    axes[0][1].set(title="open file descriptors", xlabel="tasks done", ylabel="fds")
    axes[0][0].legend(fontsize=7)
    ax = axes[1][0]
    for key, label, colour in (("belief_p99_ms", "belief update (observation -> belief)", "#009E73"),
                               ("plan_p99_ms", "plan (request -> plan)", "#0072B2")):
        pts = [(int(r["task"]), float(r[key])) for r in tasks if r.get(key)]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], ".", color=colour, label=label)
    flood = [int(r["task"]) for r in tasks if r.get("flood")]
    for t in flood:
        ax.axvspan(t - 0.5, t + 0.5, color="#D55E00", alpha=0.15, lw=0)
    ax.set(title="latency, p99 per task (shaded: during a flood)", xlabel="task", ylabel="ms", yscale="log")
    ax.legend(fontsize=7)
    ax = axes[1][1]
    x = [int(r["tasks_done"]) for r in disk]
    for key in ("cache_bytes", "snapshot_bytes", "lcmlog_bytes", "launch_log_bytes"):
        ax.plot(x, [int(r[key]) / 1e6 for r in disk], label=key.replace("_bytes", ""))
    ax.set(title="disk", xlabel="tasks done", ylabel="MB")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7)
    for a in axes.flat:
        a.set_xlim(left=0)
    fig.tight_layout()
    save(fig, args.out)


PROCESS_COLOURS = {"logger": "#999999", "models": "#E69F00", "gateway": "#56B4E9", "sim": "#009E73",
                   "estimator": "#0072B2", "planner": "#D55E00", "executor": "#CC79A7"}


def chaos(args):
    """Task times over the chaos run with every fault marked, and each process's RSS."""
    tasks = read_csv(os.path.join(args.dir, "tasks.csv"))
    faults = read_csv(os.path.join(args.dir, "faults.csv"))
    samples_path = os.path.join(args.dir, "samples.csv")
    samples = read_csv(samples_path) if os.path.exists(samples_path) or os.path.exists(samples_path + ".gz") else []
    t0 = min([int(r["start_us"]) for r in tasks] + [int(f["wall_us"]) for f in faults])
    minutes = lambda us: (int(us) - t0) / 60e6  # noqa: E731
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(12, 8), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 2]})
    ok = [r for r in tasks if r["success"] == "1"]
    bad = [r for r in tasks if r["success"] != "1"]
    ax.plot([minutes(r["start_us"]) for r in ok], [float(r["wall_s"]) for r in ok], "o", ms=3,
            color="#000000", label="task (succeeded)")
    if bad:
        ax.plot([minutes(r["start_us"]) for r in bad], [float(r["wall_s"]) for r in bad], "x", ms=7,
                color="#D55E00", label="task (failed)")
    seen = set()
    for f in faults:
        x = minutes(f["wall_us"])
        if f["kind"] == "kill":
            colour = PROCESS_COLOURS.get(f["target"], "#666666")
            label = "SIGKILL " + f["target"] if f["target"] not in seen else None
            seen.add(f["target"])
            for a in (ax, ax2):
                a.axvline(x, color=colour, lw=0.8, alpha=0.8, label=label if a is ax else None)
    def spans(start_kind, end_kind, key):
        open_at = {}
        out = []
        for f in faults:
            k = f[key] if key else ""
            if f["kind"] == start_kind:
                open_at[k] = (minutes(f["wall_us"]), f)
            elif f["kind"] == end_kind and k in open_at:
                out.append((open_at.pop(k)[0], minutes(f["wall_us"]), f))
        return out
    for a, b, f in spans("disk_full", "disk_free", None):
        for axx in (ax, ax2):
            axx.axvspan(a, b, color="#F0E442", alpha=0.35, lw=0, label="state disk full" if axx is ax else None)
    first = True
    for f in faults:
        if f["kind"] == "pause":
            a = minutes(f["wall_us"])
            m = [g for g in faults if g["kind"] == "resume" and g["target"] == f["target"] and int(g["wall_us"]) >= int(f["wall_us"])]
            b = minutes(m[0]["wall_us"]) if m else a
            ax.axvspan(a, b, color="#CC79A7", alpha=0.2, lw=0, label="SIGSTOP pause" if first else None)
            first = False
    nets = [f for f in faults if f["kind"] == "net"]
    base = nets[0]["detail"] if nets else ""
    for i, f in enumerate(nets[1:], 1):
        if "phase for" in f["detail"]:
            end = next((minutes(g["wall_us"]) for g in nets[i + 1:] if "phase over" in g["detail"]), None)
            if end is not None:
                ax.axvspan(minutes(f["wall_us"]), end, color="#56B4E9", alpha=0.15, lw=0,
                           label=f["detail"].split(": ", 1)[-1].split(" delay")[0].replace("loss_pct=", "loss ") + " %")
    ax.set(ylabel="task wall time [s]", yscale="log",
           title="chaos: task times with the faults (whole run: %s)" % base.replace("_pct", " %").replace("_ms", " ms"))
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, ncol=3, loc="upper left")
    # RSS against the run's clock (samples carry seconds since the driver started).
    if samples:
        for name in sorted({r["process"] for r in samples}):
            rows = [r for r in samples if r["process"] == name]
            ax2.plot([minutes(r["wall_us"]) for r in rows], [int(r["rss_kb"]) / 1024.0 for r in rows],
                     label=name, color=PROCESS_COLOURS.get(name))
        ax2.set(ylabel="RSS [MiB]", yscale="log")
        ax2.legend(fontsize=7, ncol=4)
    ax2.set(xlabel="minutes into the run")
    ax2.grid(True, alpha=0.3)
    fig.tight_layout()
    save(fig, args.out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    b = sub.add_parser("bench", help="Figs. 3, 4 (and 6) from a coco_bench output folder")
    b.add_argument("dir")
    b.add_argument("--adversarial", action="store_true", help="also Fig. 6 (pooled replans)")
    b.add_argument("--out-dir", default=None, help="where the figures go (default DIR)")
    b.set_defaults(func=bench)
    c = sub.add_parser("colocation", help="the fitted co-location curves")
    c.add_argument("csv")
    c.add_argument("--out", required=True)
    c.add_argument("--title", default="")
    c.set_defaults(func=colocation)
    q = sub.add_parser("quality", help="Fig. 5 as a curve over prior quality")
    q.add_argument("csv")
    q.add_argument("--out", required=True, help="output prefix (PREFIX.png/.svg/.pdf)")
    q.set_defaults(func=quality)
    lv = sub.add_parser("living", help="time per task index with and without the household memory")
    lv.add_argument("dir", help="a coco_bench --tasks-per-household output folder (its living.csv)")
    lv.add_argument("--out-dir", default=None, help="where the figures go (default DIR)")
    lv.set_defaults(func=living)
    so = sub.add_parser("soak", help="the soak test's memory, fds, latency and disk")
    so.add_argument("dir")
    so.add_argument("--out", required=True, help="output prefix (PREFIX.png/.svg/.pdf)")
    so.set_defaults(func=soak)
    ch = sub.add_parser("chaos", help="the chaos soak's task times with the faults marked")
    ch.add_argument("dir", help="scripts/soak.sh --chaos output (tasks.csv, faults.csv, samples.csv)")
    ch.add_argument("--out", required=True, help="output prefix (PREFIX.png/.svg/.pdf)")
    ch.set_defaults(func=chaos)
    ap.add_argument("--quiet", action="store_true", help="do not list the files written")
    args = ap.parse_args()
    global QUIET
    QUIET = args.quiet
    args.func(args)


if __name__ == "__main__":
    main()
