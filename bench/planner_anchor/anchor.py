#!/usr/bin/env python3
"""The planner against Fast Downward on the tasks it searched (docs/planner.md).

Reads the tasks that `coco_bench --export-tasks DIR` wrote (DIR/<layout>/<seed>/<method>/:
domain.pddl, reqNNNN.problem.pddl + reqNNNN.plan: the real task after the streams and the
plan the planner answered; reqNNNN.search.problem.pddl + .search.plan: the task of the search
whose skeleton became the answer, optimistic objects included, and that search's plan) and for
every task runs, in one run:
  - this planner's search on the exported task (coco_plan_task: parse, ground, search timed
    in-process) and its plan check on it;
  - Fast Downward (up-fast-downward in .venv) optimal, A* with LM-cut, and satisficing,
    LAMA-first; the translator's and the search's own times;
  - unified-planning's SequentialPlanValidator on this planner's plan (and on its search's).
Writes OUT/planner_anchor.csv (one row per task), OUT/planner_anchor_summary.csv and
OUT/summary.md (per layout and task kind), and OUT/planner_anchor.png.
"""
import argparse
import concurrent.futures as cf
import csv
import json
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
FIELDS = [
    "layout", "household_seed", "method", "state", "task", "valid", "valid_up", "valid_coco",
    "cost", "optimal_cost", "lama_cost", "search_cost", "search_valid", "fd_plan_valid_coco",
    "search_s", "ground_s", "fd_search_s", "fd_translate_s", "fd_total_s", "fd_wall_s",
    "lama_total_s", "request_s", "request_search_s", "objects", "ground_actions", "fd_status",
    "lama_status", "reason",
]


def fd_dir():
    import up_fast_downward  # noqa: F401  (the package ships the planner's binary)
    return Path(up_fast_downward.__file__).parent / "downward"


def run_fd(domain, problem, config, time_limit):
    """One Fast Downward run; returns (status, cost, translate_s, search_s, total_s, wall_s, plan)."""
    with tempfile.TemporaryDirectory(prefix="fd_") as tmp:
        plan = Path(tmp) / "plan"
        cmd = [sys.executable, str(fd_dir() / "fast-downward.py"), "--plan-file", str(plan),
               "--sas-file", str(Path(tmp) / "output.sas")]
        if config == "lama-first":
            cmd += ["--alias", "lama-first", str(domain), str(problem)]
        else:
            cmd += [str(domain), str(problem), "--search", config]
        t0 = time.monotonic()
        try:
            p = subprocess.run(cmd, capture_output=True, text=True, timeout=time_limit, cwd=tmp)
        except subprocess.TimeoutExpired:
            return "timeout", None, None, None, None, time.monotonic() - t0, None
        wall = time.monotonic() - t0
        out = p.stdout
        m = re.search(r"Done! \[[0-9.]+s CPU, ([0-9.]+)s wall-clock\]", out)
        translate = float(m.group(1)) if m else None
        m = re.search(r"\] Search time: ([0-9.]+)s", out)
        search = float(m.group(1)) if m else None
        m = re.search(r"\] Total time: ([0-9.]+)s", out)
        total_search = float(m.group(1)) if m else None
        m = re.search(r"\] Plan cost: ([0-9]+)", out)
        cost = int(m.group(1)) if m else None
        text = plan.read_text() if plan.exists() else None
        if cost is None:
            status = "unsolvable" if "Search stopped without finding a solution" in out else \
                f"failed (exit {p.returncode})"
        else:
            status = "solved"
        total = translate + total_search if translate is not None and total_search is not None \
            else None
        return status, cost, translate, search, total, wall, text


_UP = None


def up_validate(domain, problem, plan_path):
    """unified-planning's verdict and metric on a plan file (None when it cannot tell)."""
    global _UP
    if _UP is None:
        import unified_planning.shortcuts as sc
        from unified_planning.engines import SequentialPlanValidator
        from unified_planning.io import PDDLReader
        sc.get_environment().credits_stream = None
        _UP = (PDDLReader, SequentialPlanValidator)
    reader_cls, validator_cls = _UP
    reader = reader_cls()
    prob = reader.parse_problem(str(domain), str(problem))
    plan = reader.parse_plan(prob, str(plan_path))
    v = validator_cls()
    v.skip_checks = True  # the exported tasks leave unreachable actions' costs undefined
    res = v.validate(prob, plan)
    metric = None
    for val in (res.metric_evaluations or {}).values():
        metric = float(str(val))
    return res.status.name == "VALID", metric, res.reason


def one_task(args):
    """FD optimal + LAMA-first + UP validation for one exported task (a worker process)."""
    t, time_limit = args
    row = {}
    st, cost, tr, se, tot, wall, plan = run_fd(t["domain"], t["problem"], "astar(lmcut())",
                                               time_limit)
    row.update(fd_status=st, optimal_cost=cost, fd_translate_s=tr, fd_search_s=se,
               fd_total_s=tot, fd_wall_s=wall, fd_plan=plan)
    st, cost, _, _, tot, _, _ = run_fd(t["domain"], t["problem"], "lama-first", time_limit)
    row.update(lama_status=st, lama_cost=cost, lama_total_s=tot)
    try:
        ok, metric, _ = up_validate(t["domain"], t["problem"], t["plan"])
        row["valid_up"] = int(ok)
        row["up_cost"] = metric
    except Exception as e:  # noqa: BLE001: a parse failure is a result to report
        row["valid_up"] = ""
        row["reason"] = f"unified-planning: {type(e).__name__}: {e}"[:200]
    return t["key"], row


def collect(tasks_dir):
    out = []
    for dom in sorted(Path(tasks_dir).glob("*/*/*/domain.pddl")):
        d = dom.parent
        method, seed, layout = d.name, d.parent.name, d.parent.parent.name
        for prob in sorted(d.glob("req*.problem.pddl")):
            stem = prob.name.split(".")[0]
            kind = "search" if ".search." in prob.name else "real"
            plan = d / (stem + (".search.plan" if kind == "search" else ".plan"))
            meta = json.loads((d / (stem + ".json")).read_text())
            out.append(dict(key=(layout, seed, method, stem, kind), domain=dom, problem=prob,
                            plan=plan, meta=meta, layout=layout, seed=seed, method=method,
                            state=stem, kind=kind))
    return out


def ours(tasks, build, config, repeat, fd_plans=None):
    """coco_plan_task over all tasks (one process): this planner's search and plan checks."""
    with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
        for t in tasks:
            plan = fd_plans.get(t["key"]) if fd_plans is not None else t["plan"]
            f.write(f"{t['domain']} {t['problem']} {plan or ''}\n")
        lst = f.name
    p = subprocess.run([str(Path(build) / "bin" / "coco_plan_task"), "--config", config, "--list",
                        lst, "--repeat", str(repeat)], capture_output=True, text=True)
    os.unlink(lst)
    lines = [json.loads(x) for x in p.stdout.splitlines() if x.strip()]
    if len(lines) != len(tasks):
        sys.exit(f"anchor: coco_plan_task answered {len(lines)} of {len(tasks)} tasks: {p.stderr}")
    return {t["key"]: r for t, r in zip(tasks, lines)}


def fmt(v):
    if v is None:
        return ""
    if isinstance(v, float):
        return f"{v:.9g}"
    return v


def summarise(rows, out):
    groups = {}
    for r in rows:
        groups.setdefault((r["layout"], r["task"]), []).append(r)
    summary = []
    for (layout, kind), rs in sorted(groups.items()):
        n = len(rs)
        solved = [r for r in rs if r["optimal_cost"] not in ("", None) and r["cost"] not in ("", None)]
        ratios = [float(r["cost"]) / float(r["optimal_cost"]) if float(r["optimal_cost"]) > 0 else 1.0
                  for r in solved]
        lama = [r for r in solved if r["lama_cost"] not in ("", None)]
        timed = [r for r in solved if r["search_s"] and r["fd_total_s"] and r["fd_search_s"]]
        med = lambda xs: statistics.median(xs) if xs else float("nan")  # noqa: E731
        summary.append(dict(
            layout=layout, task=kind, tasks=n,
            coverage=len(solved) / n if n else float("nan"),
            valid=sum(1 for r in rs if r["valid"] == 1) / n if n else float("nan"),
            cost_ratio_median=med(ratios), cost_ratio_max=max(ratios) if ratios else float("nan"),
            within_0_5pct=sum(1 for x in ratios if x <= 1.005) / len(ratios) if ratios else float("nan"),
            not_worse_than_lama=sum(1 for r in lama if float(r["cost"]) <= float(r["lama_cost"]))
            / len(lama) if lama else float("nan"),
            speedup_vs_fd_search=med([float(r["fd_search_s"]) / float(r["search_s"]) for r in timed]),
            speedup_vs_fd_total=med([float(r["fd_total_s"]) / float(r["search_s"]) for r in timed]),
            request_vs_fd_total=med([float(r["fd_total_s"]) / float(r["request_s"]) for r in timed
                                     if r["request_s"]]),
            search_s_median=med([float(r["search_s"]) for r in timed]),
            fd_total_s_median=med([float(r["fd_total_s"]) for r in timed]),
            request_s_median=med([float(r["request_s"]) for r in timed if r["request_s"]]),
        ))
    keys = list(summary[0].keys()) if summary else []
    with open(out / "planner_anchor_summary.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for s in summary:
            w.writerow({k: fmt(v) for k, v in s.items()})
    lines = ["| layout | task | tasks | FD optimal solved | valid | cost / optimum: median, max | "
             "within 0.5 % | <= LAMA-first | FD search / ours | FD translate+search / ours | "
             "FD translate+search / our whole request |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for s in summary:
        lines.append(
            f"| {s['layout']} | {s['task']} | {s['tasks']} | {100 * s['coverage']:.1f} % | "
            f"{100 * s['valid']:.1f} % | {s['cost_ratio_median']:.4f}, {s['cost_ratio_max']:.4f} | "
            f"{100 * s['within_0_5pct']:.1f} % | {100 * s['not_worse_than_lama']:.1f} % | "
            f"{s['speedup_vs_fd_search']:.1f}x | {s['speedup_vs_fd_total']:.0f}x | "
            f"{s['request_vs_fd_total']:.2f}x |")
    (out / "summary.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return summary


def figure(rows, out):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("anchor: no matplotlib, figure not drawn", file=sys.stderr)
        return
    layouts = sorted({r["layout"] for r in rows})
    fig, axes = plt.subplots(1, 2, figsize=(11, 4))
    for k, kind in enumerate(("real", "search")):
        ax = axes[k]
        data_c, data_t = [], []
        for l in layouts:
            rs = [r for r in rows if r["layout"] == l and r["task"] == kind and r["optimal_cost"]
                  not in ("", None) and r["search_s"] and r["fd_total_s"]]
            data_c.append([float(r["cost"]) / float(r["optimal_cost"]) for r in rs] or [float("nan")])
            data_t.append([float(r["fd_total_s"]) / float(r["search_s"]) for r in rs] or [float("nan")])
        ax.boxplot(data_t, tick_labels=layouts, showfliers=True)
        ax.set_yscale("log")
        ax.axhline(50, color="r", lw=0.8, ls="--")
        ax.set_title(f"{kind} task: FD translate+search / our search\n(cost / optimum max: " +
                     ", ".join(f"{max(c):.3f}" for c in data_c) + ")", fontsize=9)
        ax.set_ylabel("speed-up (log)")
    fig.tight_layout()
    for ext in ("png", "svg"):
        fig.savefig(out / f"planner_anchor.{ext}", dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--tasks", required=True, help="folder coco_bench --export-tasks wrote")
    ap.add_argument("--out", required=True)
    ap.add_argument("--build", default=str(ROOT / "build"))
    ap.add_argument("--config", default=str(ROOT / "config" / "coco.yaml"))
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--repeat", type=int, default=5, help="our searches per task (median time)")
    ap.add_argument("--fd-time-limit", type=float, default=120.0, help="per Fast Downward run [s]")
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    tasks = collect(a.tasks)
    if not tasks:
        print(f"anchor: no exported tasks under {a.tasks}", file=sys.stderr)
        return 1
    print(f"anchor: {len(tasks)} tasks", file=sys.stderr)
    t0 = time.monotonic()
    mine = ours(tasks, a.build, a.config, a.repeat)
    fd = {}
    with cf.ProcessPoolExecutor(max_workers=a.jobs) as ex:
        for i, (key, row) in enumerate(ex.map(one_task, [(t, a.fd_time_limit) for t in tasks]), 1):
            fd[key] = row
            if i % 100 == 0 or i == len(tasks):
                print(f"anchor: {i}/{len(tasks)} tasks, {time.monotonic() - t0:.0f} s", file=sys.stderr)
    # Fast Downward's optimal plans read back by this planner's checker: the two agree on
    # what the task means.
    with tempfile.TemporaryDirectory() as tmp:
        fd_plans = {}
        for i, t in enumerate(tasks):
            if fd[t["key"]].get("fd_plan"):
                p = Path(tmp) / f"{i}.plan"
                p.write_text(fd[t["key"]]["fd_plan"])
                fd_plans[t["key"]] = p
        back = ours(tasks, a.build, a.config, 1, fd_plans)
    rows = []
    for t in tasks:
        m, f, b, meta = mine[t["key"]], fd[t["key"]], back[t["key"]], t["meta"]
        valid_coco = int(bool(m.get("plan_valid")))
        valid_up = f.get("valid_up", "")
        valid = int(valid_coco == 1 and valid_up == 1)
        rows.append(dict(
            layout=t["layout"], household_seed=t["seed"], method=t["method"], state=t["state"],
            task=t["kind"], valid=valid, valid_up=valid_up, valid_coco=valid_coco,
            cost=int(m["plan_cost"]) if m.get("plan_valid") else "",
            optimal_cost=f.get("optimal_cost"), lama_cost=f.get("lama_cost"),
            search_cost=int(m["cost"]) if m.get("status") == "solved" else "",
            search_valid=int(m.get("status") == "solved"),
            fd_plan_valid_coco=int(bool(b.get("plan_valid"))) if f.get("fd_plan") else "",
            search_s=m.get("search_s"), ground_s=m.get("ground_s"),
            fd_search_s=f.get("fd_search_s"), fd_translate_s=f.get("fd_translate_s"),
            fd_total_s=f.get("fd_total_s"), fd_wall_s=f.get("fd_wall_s"),
            lama_total_s=f.get("lama_total_s"), request_s=meta.get("planning_time_s"),
            request_search_s=meta.get("search_s"),
            objects=meta.get("search_objects" if t["kind"] == "search" else "objects"),
            ground_actions=m.get("ground_actions"), fd_status=f.get("fd_status"),
            lama_status=f.get("lama_status"),
            reason=(m.get("plan_reason") or f.get("reason") or m.get("error") or ""),
        ))
    rows.sort(key=lambda r: (r["layout"], int(r["household_seed"]), r["method"], r["state"], r["task"]))
    with open(out / "planner_anchor.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS)
        w.writeheader()
        for r in rows:
            w.writerow({k: fmt(r[k]) for k in FIELDS})
    summarise(rows, out)
    figure(rows, out)
    print(f"anchor: {len(rows)} rows in {out / 'planner_anchor.csv'} ({time.monotonic() - t0:.0f} s)",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
