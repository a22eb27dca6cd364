#!/usr/bin/env python3
"""The paper's Fig. 5 as a curve: how good must a model be before MCQA pays?

Runs MCQA and MCQA with Co-Model on one layout (6r12s x 50 households by default) with priors
of known quality, against Baseline on the same households, and writes one row per (prior,
method, calibration) to <out>/quality_curve.csv:

  * the stand-in for a hosted model (modules/llm/model_servers/standin_server.py, a REFERENCE) at
    several quality levels, through the gateway's real lettered-MCQA path;
  * every local candidate: Gemma-3-270M (the offline default), SmolLM2-135M, the train-split
    base rate alone, and Gemma x base rate (the earlier product prior);

each as the paper uses it (the model's answer as it is: prior_source model) and calibrated
(coco_bench --fit-calibration on val households of the same layout, then prior_source
calibrated). The x-axis of a prior is its measured test-split surface gain share
(coco_prior_eval --split test, the model's answer as it is); the y-axis is the paired
difference in cumulative time (and replans) to Baseline with its 95 % CI, from coco_bench's
summary.csv. scripts/plots/coco_plots.py quality draws the figure.

    bench/quality/quality_curve.py --housekeep ../shared/housekeep/housekeep_rankings.csv \\
        --out build/artifacts/quality

It starts the model servers it needs on loopback (the stand-in on 18085, Gemma + embeddings
on 18081/18082 unless already up, SmolLM2 on 18084) and stops what it started. Resumable:
coco_bench skips rows already in <out>/bench/episodes.csv. Progress on stderr; the CSV path
on stdout.
"""
import argparse
import csv
import os
import re
import signal
import subprocess
import sys
import time
import urllib.request

sys.path.insert(0, os.path.dirname(__file__))
import benchtools as bt  # noqa: E402

ROOT = bt.ROOT
TOOL = "quality_curve"


def log(msg):
    bt.log(TOOL, msg)


def run(cmd, capture=False):
    return bt.run(TOOL, cmd, capture)


def write_overlay(path, values):
    bt.write_overlay(TOOL, path, values)


def up(port):
    try:
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/health", timeout=2) as r:
            return r.status == 200
    except Exception:
        return False


class Servers:
    """Starts run_model_servers.sh instances that are not already up; stops them at exit."""

    def __init__(self, housekeep):
        self.procs = []
        self.housekeep = housekeep

    def ensure(self, name, ports, args):
        if all(up(p) for p in ports):
            log(f"{name}: already up on {ports}")
            return
        cmd = [os.path.join(ROOT, "modules/llm/model_servers/run_model_servers.sh")] + args + ["--wait-ready"]
        log(f"starting {name}: {' '.join(cmd)}")
        p = subprocess.Popen(cmd, cwd=ROOT, stdout=sys.stderr, stderr=sys.stderr,
                             start_new_session=True)
        self.procs.append(p)
        for _ in range(600):
            if all(up(q) for q in ports):
                return
            if p.poll() is not None:
                raise SystemExit(f"quality_curve: {name} exited with {p.returncode}")
            time.sleep(0.5)
        raise SystemExit(f"quality_curve: {name} not ready on {ports} after 300 s")

    def stop(self):
        for p in self.procs:
            try:
                os.killpg(p.pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        for p in self.procs:
            p.wait()


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--housekeep", required=True)
    ap.add_argument("--splits", default=None)
    ap.add_argument("--out", required=True)
    ap.add_argument("--layout", default="6r12s")
    ap.add_argument("--problems", type=int, default=50)
    ap.add_argument("--fit-problems", type=int, default=100, help="val households per calibration fit")
    ap.add_argument("--shrink-problems", type=int, default=30, help="val households per shrink level")
    ap.add_argument("--qualities", default="0,0.25,0.5,0.75,0.9,1")
    ap.add_argument("--locals", default="gemma,smollm2,base_rate,product",
                    help="local candidates (gemma, smollm2, base_rate, product; '' = none)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--build", default=os.environ.get("COCO_BUILD_DIR", os.path.join(ROOT, "build")))
    a = ap.parse_args()
    bindir = os.path.join(a.build, "bin")
    out = os.path.abspath(a.out)
    cfgdir = os.path.join(out, "configs")
    bench_out = os.path.join(out, "bench")
    os.makedirs(cfgdir, exist_ok=True)
    splits = ["--splits", a.splits] if a.splits else []

    # Every prior: name, kind, quality, base config, llm overrides, prior source of the raw row.
    priors = []
    for q in [float(x) for x in a.qualities.split(",") if x.strip()]:
        priors.append({"name": f"standin_q{q:.2f}", "kind": "standin", "quality": q,
                       "base": "config/standin.yaml",
                       "llm": {"model": f"annotator-standin-q{q:.2f}"}, "source": "model"})
    local = {
        "gemma": {"base": "config/coco.yaml", "llm": {}, "source": "model"},
        "smollm2": {"base": "config/coco.yaml",
                    "llm": {"completions_base_url": "http://127.0.0.1:18084/v1",
                            "model": "smollm2-135m-instruct-q4_1"}, "source": "model"},
        "base_rate": {"base": "config/coco.yaml", "llm": {}, "source": "base_rate"},
        "product": {"base": "config/coco.yaml", "llm": {}, "source": "model_x_base_rate"},
    }
    for n in [x for x in a.locals.split(",") if x.strip()]:
        if n not in local:
            raise SystemExit(f"quality_curve: unknown local candidate '{n}' (gemma, smollm2, base_rate, product)")
        priors.append(dict(local[n], name=n, kind="local", quality=""))

    servers = Servers(a.housekeep)
    try:
        if any(p["kind"] == "standin" for p in priors):
            servers.ensure("stand-in", [18085], ["--only", "standin", "--housekeep", a.housekeep])
        servers.ensure("gemma + embeddings", [18081, 18082], [])
        if any(p["name"] == "smollm2" for p in priors):
            servers.ensure("smollm2", [18084], ["--only", "llm", "--llm-port", "18084", "--model",
                                                os.path.join(ROOT, ".venv/models/SmolLM2-135M-Instruct.Q4_1.gguf")])
        bench = [os.path.join(bindir, "coco_bench"), "--housekeep", a.housekeep, *splits,
                 "--layouts", a.layout, "--problems", str(a.problems), "--jobs", str(a.jobs),
                 "--out", bench_out]
        run(bench + ["--methods", "baseline"])
        rows = []
        for p in priors:
            overlay = os.path.join(cfgdir, p["name"] + ".yaml")
            cal = os.path.join(cfgdir, p["name"] + "_bench_calibration.yaml")
            values = {"prior": {"calibration": {"benchmark": cal}}}
            if p["llm"]:
                values["llm"] = p["llm"]
            write_overlay(overlay, values)
            files = [p["base"], overlay]
            cfg = bt.config_args(files)
            # Quality on test objects: the prior as the raw row uses it.
            rep = run([os.path.join(bindir, "coco_prior_eval"), "--housekeep", a.housekeep,
                       *cfg, "--split", "test", "--skip-toggle",
                       *(["--splits", a.splits] if a.splits else []),
                       "--source", p["source"]], capture=True)
            share = {k: float(v) for k, v in re.findall(r"^(room|surface)_gain_share: (-?[\d.]+)$", rep, re.M)}
            # The paper's use (raw) and calibrated on val households of this layout.
            run(bench + [*cfg, "--prior-source", p["source"], "--methods", "mcqa,mcqa_comodel",
                         "--variant", p["name"]])
            if p["source"] == "model":  # base_rate and product are fixed mixtures already
                # Calibrated: the likelihood fit on val households of this layout (seed 1001),
                # then the shrink chosen on other val households (seed 2002), as for the sweep.
                run([os.path.join(bindir, "coco_bench"), "--housekeep", a.housekeep, *splits,
                     *cfg, "--prior-source", p["source"], "--layouts", a.layout,
                     "--problems", str(a.fit_problems), "--seed", "1001",
                     "--fit-calibration", cal])
                run([sys.executable, os.path.join(ROOT, "bench/quality/choose_shrink.py"),
                     "--housekeep", a.housekeep, *cfg, "--layouts", a.layout,
                     "--problems", str(a.shrink_problems), "--levels", "0,0.5,0.9,1",
                     "--jobs", str(a.jobs), "--build", a.build,
                     "--out", os.path.join(out, "shrink", p["name"])], capture=True)
                run(bench + [*cfg, "--prior-source", "calibrated",
                             "--methods", "mcqa,mcqa_comodel", "--variant", p["name"] + "_cal"])
            rows.append((p, share))
        # Join with coco_bench's numbers (the summary of every run together).
        run([os.path.join(bindir, "coco_bench"), "merge", bench_out, "--out", os.path.join(out, "all")])
        summary = bt.read_summary(os.path.join(out, "all", "summary.csv"))
        def shrink_of(p):
            cal = os.path.join(cfgdir, p["name"] + "_bench_calibration.yaml")
            m = re.search(r"^shrink:\s*([\d.]+)", open(cal).read(), re.M) if os.path.exists(cal) else None
            return m.group(1) if m else ""

        path = os.path.join(out, "quality_curve.csv")
        fields = ["prior", "kind", "quality", "surface_gain_share", "room_gain_share", "method",
                  "calibrated", "shrink", "n", "successes", "fallbacks", "time_vs_baseline_mean_s",
                  "time_vs_baseline_ci_s", "replans_vs_baseline_mean", "replans_vs_baseline_ci",
                  "time_reduction_vs_baseline", "layout"]
        with open(path, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=fields)
            w.writeheader()
            for p, share in rows:
                for method in ["mcqa", "mcqa_comodel"]:
                    for calibrated, suffix in [(0, ""), (1, "_cal")]:
                        s = summary.get((a.layout, f"{method}@{p['name']}{suffix}"))
                        if s is None:
                            continue
                        w.writerow({"prior": p["name"], "kind": p["kind"], "quality": p["quality"],
                                    "surface_gain_share": share.get("surface", ""),
                                    "room_gain_share": share.get("room", ""), "method": method,
                                    "calibrated": calibrated,
                                    "shrink": shrink_of(p) if calibrated else "",
                                    "n": s["n"], "successes": s["successes"],
                                    "fallbacks": s["fallbacks"],
                                    "time_vs_baseline_mean_s": s["time_vs_baseline_mean_s"],
                                    "time_vs_baseline_ci_s": s["time_vs_baseline_ci_s"],
                                    "replans_vs_baseline_mean": s["replans_vs_baseline_mean"],
                                    "replans_vs_baseline_ci": s["replans_vs_baseline_ci"],
                                    "time_reduction_vs_baseline": s["time_reduction_vs_baseline"],
                                    "layout": a.layout})
        log(f"wrote {path}")
        print(path)
    finally:
        servers.stop()


if __name__ == "__main__":
    main()
