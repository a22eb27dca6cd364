#!/usr/bin/env python3
"""Chooses the shrink (final mix with uniform) of a prior calibration on val episodes.

The likelihood fit (coco_bench --fit-calibration) gives the belief that best explains where
val targets are; the planner's DetectCost = c_a / bel can still turn small belief differences
into long drives. This runs Baseline and the calibrated MCQA methods on val households
(generator target split val, a seed the fit did not use) with the calibration's answers mixed
with uniform by each lambda (always including 1: exactly the uniform belief, i.e. the method
without a prior: Baseline for MCQA, Co-Model for MCQA with Co-Model), and writes into the
calibration file the lambda whose mean time reduction against the same method at lambda 1
(averaged over layouts and methods) is largest; ties go to the larger lambda (the more
cautious prior). So the chosen prior never loses time on val.

    bench/quality/choose_shrink.py --housekeep ../shared/housekeep/housekeep_rankings.csv \\
        --config config/coco.yaml --out build/artifacts/shrink/gemma

The calibration file is the stack's prior.calibration.benchmark (with config/bench.yaml). Progress on stderr; the
table of lambdas on stdout.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
import benchtools as bt  # noqa: E402

TOOL = "choose_shrink"


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--housekeep", required=True)
    ap.add_argument("--config", action="append", default=None,
                    help="stacked config files (repeat; default config/coco.yaml)")
    ap.add_argument("--out", required=True)
    ap.add_argument("--levels", default="0,0.25,0.5,0.75,0.9,1")
    ap.add_argument("--methods", default="mcqa,mcqa_comodel")
    ap.add_argument("--layouts", default="4r8s,4r16s,6r12s,6r24s,8r16s,8r32s")
    ap.add_argument("--problems", type=int, default=20)
    ap.add_argument("--seed", default="2002", help="household seed (not the fit's)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--dry-run", action="store_true", help="do not write the chosen lambda")
    ap.add_argument("--build", default=os.environ.get("COCO_BUILD_DIR", os.path.join(bt.ROOT, "build")))
    a = ap.parse_args()
    files = a.config or ["config/coco.yaml"]
    values = bt.config_values(a.build, files)
    cal = os.path.join(bt.ROOT, values["prior.calibration.benchmark"])
    # Rows of the stand-in are references and must say so (coco_bench refuses it otherwise).
    prefix = "standin_" if values["llm.model"].startswith("annotator-standin") else ""
    label = lambda lam: f"{prefix}shrink{lam:g}"
    if not os.path.isfile(cal):
        raise SystemExit(f"{TOOL}: calibration file {cal} (prior.calibration.benchmark of {files}) missing")
    out = os.path.abspath(a.out)
    os.makedirs(out, exist_ok=True)
    bench = [os.path.join(a.build, "bin", "coco_bench"), "--housekeep", a.housekeep,
             "--target-split", "val", "--seed", a.seed, "--layouts", a.layouts,
             "--problems", str(a.problems), "--jobs", str(a.jobs), "--out", os.path.join(out, "bench")]
    bt.run(TOOL, bench + [*bt.config_args(files), "--methods", "baseline"])
    levels = sorted({float(x) for x in a.levels.split(",")} | {1.0})  # 1: the method without a prior
    base_text = open(cal).read()
    for lam in levels:
        path = os.path.join(out, f"calibration_shrink{lam:g}.yaml")
        with open(path, "w") as f:
            f.write(base_text)
        bt.set_shrink(path, lam, "candidate")
        cfg = os.path.join(out, f"config_shrink{lam:g}.yaml")
        bt.write_overlay(TOOL, cfg, {"prior": {"calibration": {"benchmark": path}}})
        bt.run(TOOL, bench + [*bt.config_args(files + [cfg]), "--methods", a.methods,
                              "--variant", label(lam)])
    # The summary of every run together (each run's own summary covers its methods only).
    bt.run(TOOL, [os.path.join(a.build, "bin", "coco_bench"), "merge", os.path.join(out, "bench"),
                  "--out", os.path.join(out, "all")])
    summary = bt.read_summary(os.path.join(out, "all", "summary.csv"))
    layouts = a.layouts.split(",")
    methods = a.methods.split(",")
    # Each method against itself without a prior (shrink 1: Baseline for MCQA, Co-Model for
    # MCQA with Co-Model): the shrink changes only the prior.
    def mean_time(l, m, lam):
        s = summary.get((l, f"{m}@{label(lam)}"))
        return float(s["time_mean_s"]) if s else None

    rows = []
    for lam in levels:
        red, rel, slower = [], [], 0
        for l in layouts:
            for m in methods:
                s = summary.get((l, f"{m}@{label(lam)}"))
                if s is None or s["time_reduction_vs_baseline"] == "":
                    continue
                red.append(float(s["time_reduction_vs_baseline"]))
                t, t1 = mean_time(l, m, lam), mean_time(l, m, 1.0)
                if t is not None and t1:
                    rel.append(1.0 - t / t1)
                mu, ci = s["time_vs_baseline_mean_s"], s["time_vs_baseline_ci_s"]
                if mu and ci and float(mu) - float(ci) > 0:
                    slower += 1
        avg = lambda v: sum(v) / len(v) if v else float("nan")
        rows.append((lam, avg(rel), avg(red), slower, len(red)))
    print("| shrink | mean reduction vs the same method without a prior (val) | vs Baseline | "
          "cells significantly slower than Baseline | cells |")
    print("|---|---|---|---|---|")
    for lam, r, rb, s, n in rows:
        print(f"| {lam:g} | {100 * r:.1f} % | {100 * rb:.1f} % | {s} | {n} |")
    best = max(rows, key=lambda t: (t[1], t[0]))
    note = (f"chosen on val episodes: {a.problems} households x {len(layouts)} layouts, seed {a.seed}, "
            f"methods {a.methods}; mean reduction {100 * best[1]:.1f} % against the methods without a prior "
            f"(bench/quality/choose_shrink.py, levels {a.levels})")
    bt.log(TOOL, f"best shrink {best[0]:g}: {note}")
    if not a.dry_run:
        bt.set_shrink(cal, best[0], note)
        bt.log(TOOL, f"wrote shrink {best[0]:g} into {cal}")


if __name__ == "__main__":
    main()
