#!/usr/bin/env python3
"""This planner's search under other configs on the tasks of a finished anchor run.

    .venv/bin/python bench/planner_anchor/heuristics.py --anchor DIR \\
        --config hff=CFG_A --config hmax=CFG_B

Reads DIR/planner_anchor.csv (Fast Downward's optimum per task) and the tasks in DIR/tasks,
runs coco_plan_task with each config on every task (the same exported tasks, the same run),
and writes DIR/heuristics.csv (one row per task and config: cost, optimal_cost, search_s) and
DIR/heuristics.md (per layout and task kind: cost / optimum median and max, share within
0.5 %, median and max search time).
"""
import argparse
import csv
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--anchor", required=True, help="an anchor.py output folder")
    ap.add_argument("--config", action="append", required=True, help="NAME=config.yaml")
    ap.add_argument("--build", default=str(ROOT / "build"))
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    d = Path(a.anchor)
    rows = list(csv.DictReader(open(d / "planner_anchor.csv")))
    tasks = []
    for r in rows:
        base = d / "tasks" / r["layout"] / r["household_seed"] / r["method"]
        prob = base / (r["state"] + (".search" if r["task"] == "search" else "") + ".problem.pddl")
        tasks.append((r, base / "domain.pddl", prob))
    out = []
    for spec in a.config:
        name, cfg = spec.split("=", 1)
        with tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False) as f:
            for _, dom, prob in tasks:
                f.write(f"{dom} {prob}\n")
        p = subprocess.run([str(Path(a.build) / "bin" / "coco_plan_task"), "--config", cfg,
                            "--list", f.name, "--repeat", str(a.repeat)],
                           capture_output=True, text=True)
        res = [json.loads(x) for x in p.stdout.splitlines() if x.strip()]
        if len(res) != len(tasks):
            sys.exit(f"heuristics: {name}: {len(res)} of {len(tasks)} answers: {p.stderr}")
        for (r, _, _), m in zip(tasks, res):
            out.append(dict(layout=r["layout"], household_seed=r["household_seed"], method=r["method"],
                            state=r["state"], task=r["task"], config=name,
                            cost=int(m["cost"]) if m.get("status") == "solved" else "",
                            optimal_cost=r["optimal_cost"], search_s=m.get("search_s")))
    with open(d / "heuristics.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(out[0].keys()))
        w.writeheader()
        w.writerows(out)
    lines = ["| layout | task | config | tasks | cost / optimum: median, max | within 0.5 % | "
             "search: median, max [ms] |", "|---|---|---|---|---|---|---|"]
    groups = {}
    for o in out:
        groups.setdefault((o["layout"], o["task"], o["config"]), []).append(o)
    for (l, t, c), v in sorted(groups.items()):
        ok = [o for o in v if o["cost"] != "" and o["optimal_cost"] not in ("", None)]
        rat = [o["cost"] / float(o["optimal_cost"]) if float(o["optimal_cost"]) > 0 else 1.0 for o in ok]
        ts = [float(o["search_s"]) for o in ok]
        lines.append(f"| {l} | {t} | {c} | {len(v)} | {statistics.median(rat):.4f}, {max(rat):.4f} | "
                     f"{100 * sum(x <= 1.005 for x in rat) / len(rat):.1f} % | "
                     f"{1e3 * statistics.median(ts):.3f}, {1e3 * max(ts):.3f} |")
    (d / "heuristics.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0


if __name__ == "__main__":
    sys.exit(main())
