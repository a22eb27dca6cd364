#!/usr/bin/python3
"""The soak and load test of the real multi-process stack (scripts/soak.sh wraps this).

Two halves:
  run    (outside the namespace) generates the households, writes the soak's config and
         launch file, runs `coco-launch --isolated` with this script's `drive` as the oneshot,
         prints the summary line, and draws the plot if the plotting program can.
  drive  (the launch set's oneshot, inside the namespace) sends the tasks with coco_run_task
         (--load-layout: the simulator loads each task's household on COCO_SIM_SCENARIO), runs
         the floods (coco_flood) in load mode, samples every process of the set from /proc,
         reads the message timestamps from the lcm-logger file, and writes the CSVs.

stdout carries only the summary (run) or nothing (drive); progress goes to stderr.
Every random choice comes from --seed.
"""
# The drive half is in modules of its own beside this file: coco_soak_drive.py (Driver),
# coco_soak_lcmlog.py (LcmLogReader), coco_soak_proc.py (the /proc and disk samples), and
# coco_soak_common.py (log, p99), which both halves use.
import argparse
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time

import coco_chaos
from coco_soak_common import log
from coco_soak_drive import Driver

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
# Every channel the stack subscribes to (coco_flood --channel takes these).
FLOOD_CHANNELS = ["COCO_OBSERVATION", "COCO_BELIEF", "COCO_PLAN_REQUEST", "COCO_PLAN",
                  "COCO_ACTION_CMD", "COCO_ACTION_STATUS", "COCO_ROBOT_STATE", "COCO_WORLD",
                  "COCO_TASK", "COCO_LLM_REQUEST", "COCO_LLM_REPLY"]


# ---------------------------------------------------------------------------------------
# run: outside the namespace


def load_yaml(path):
    import yaml
    with open(path) as f:
        return yaml.safe_load(f)


def make_households(args, build, hdir):
    os.makedirs(hdir, exist_ok=True)
    kinds = args.layouts.split(",")
    paths = []
    for i in range(args.households):
        kind = kinds[i % len(kinds)]
        seed = args.seed * 1000 + i
        out = os.path.join(hdir, "h%03d_%s_%d.yaml" % (i, kind, seed))
        if not os.path.exists(out):
            subprocess.run([os.path.join(build, "bin", "coco_generate"), "--housekeep", args.housekeep,
                            "--splits", args.splits, "--layout", kind, "--seed", str(seed), "--out", out],
                           check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        paths.append(out)
    return paths


def make_tasks(args, households):
    """Task i: household i % H, its (i // H) % T-th target (0: the household's own task)."""
    rng = random.Random(args.seed)
    per = []
    for path in households:
        h = load_yaml(path)
        surfaces = [s["name"] for s in h["surfaces"]]
        # Targets are object classes (what a look reports), one object per class, not the
        # task's: an instance name like peppermint_2 is never detected (coco_run_task now
        # refuses it; the first 300-task run lost 6 tasks to it).
        seen = {h["task"]["target"]}
        objs = []
        for o in h["objects"]:
            if o["class"] not in seen:
                seen.add(o["class"])
                objs.append(o)
        rng.shuffle(objs)
        targets = [(h["task"]["target"], h["task"]["goal_surface"])]
        for o in objs[:max(0, args.targets_per_household - 1)]:
            goal = rng.choice([s for s in surfaces if s != o["surface"]])
            targets.append((o["class"], goal))
        per.append(targets)
    tasks = []
    for i in range(args.tasks):
        hi = i % len(households)
        targets = per[hi]
        target, goal = targets[(i // len(households)) % len(targets)]
        tasks.append({"index": i, "household": households[hi], "target": target, "goal": goal})
    return tasks


def write_overlay(dst, cache_path):
    """The soak's own overlay (stacked after config/coco.yaml and config/bench.yaml, the way
    coco_bench configures generated households: docs/configuration.md): its response cache."""
    with open(dst, "w") as f:
        f.write("# coco_soak: stacked after config/coco.yaml and config/bench.yaml\n"
                "llm:\n  cache_path: %s\n" % json.dumps(cache_path))


def write_launch(src, dst, state, out, plan_path, logger_split_mb):
    launch = load_yaml(src)
    procs = [p for p in launch["processes"] if p["name"] != "task"]
    for p in procs:
        if p["name"] == "logger":
            # Bounded recording: at most 4 files of about logger_split_mb each, whatever the
            # recorder's restarts (coco_record.sh starts every run in a new file; lcm-logger's
            # own --rotate appends to the file it finds and counts the split per process).
            p["command"] = ("%s --keep 4 --split-mb %g %s/lcmlog/run.lcmlog --quiet"
                            % (os.path.join(ROOT, "scripts/lib/coco_record.sh"), logger_split_mb, state))
    procs.append({"name": "soak",
                  "command": ["/usr/bin/python3", "-u", os.path.join(ROOT, "scripts/lib/coco_soak.py"),
                              "drive", "--plan", plan_path],
                  "oneshot": True, "required": False})
    launch["processes"] = procs
    launch["name"] = "soak"
    import yaml
    with open(dst, "w") as f:
        yaml.safe_dump(launch, f, sort_keys=False)


def cmd_run(args):
    # Until the stack runs (run_stack forwards signals to it), a SIGTERM still unwinds through
    # the finally blocks (the state disk is unmounted).
    signal.signal(signal.SIGTERM, lambda *a: sys.exit(143))
    build = os.path.abspath(os.environ.get("COCO_BUILD_DIR", os.path.join(ROOT, "build")))
    for b in ["coco_llm_gateway", "coco_sim", "coco_estimator", "coco_planner", "coco_executor",
              "coco_run_task", "coco_generate", "coco_flood", "coco_ping"]:
        if not os.access(os.path.join(build, "bin", b), os.X_OK):
            log("%s/bin/%s missing: build it first (ninja -C %s %s)" % (build, b, build, b))
            return 2
    state = os.path.abspath(args.state or os.path.join(build, "state", "soak"))
    out = os.path.abspath(args.out or os.path.join(build, "artifacts", "soak"))
    try:
        chaos = coco_chaos.plan_from_args(args, build)
    except ValueError as e:
        log(str(e))
        return 2
    # The output folder is cleared for the new run, but only if it is one a soak wrote (its
    # launch.log) or empty: a mistyped --out never deletes the user's files.
    if os.path.isdir(out) and os.listdir(out) and not os.path.exists(os.path.join(out, "launch.log")):
        log("--out %s: folder exists, is not empty and is not a soak's output (no launch.log);"
            " give a new or empty folder" % out)
        return 2
    # Where the stack keeps its state (snapshots, episode, LLM cache, recording): the state
    # folder, or with --chaos --disk-mb a small tmpfs in it that the chaos fills.
    sdir = os.path.join(state, "disk") if chaos and chaos["disk_mb"] > 0 else state
    # A fresh state every run except the households (deterministic from the seed) and the
    # cache copy (a warm cache is what a robot that works all day has).
    for sub in ["lcmlog", "run"]:
        shutil.rmtree(os.path.join(state, sub), ignore_errors=True)
    for f in ["estimator.snapshot", "executor.json", "sim.json"]:
        if os.path.exists(os.path.join(state, f)):
            os.remove(os.path.join(state, f))
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(os.path.join(state, "lcmlog"), exist_ok=True)
    os.makedirs(out, exist_ok=True)
    cache = os.path.join(state, "llm_cache.sqlite")
    src_cache = os.path.join(ROOT, load_yaml(os.path.join(ROOT, "config/coco.yaml"))["llm"]["cache_path"])
    if not os.path.exists(cache) and os.path.exists(src_cache):
        shutil.copyfile(src_cache, cache)
        log("cache: copied %s to %s" % (src_cache, cache))
    disk = None
    if sdir != state:
        size = (os.path.getsize(cache) if os.path.exists(cache) else 0) + chaos["disk_mb"] * 2**20
        disk = coco_chaos.StateDisk(sdir, size)
        disk.mount()
        if os.path.exists(cache):
            shutil.copyfile(cache, os.path.join(sdir, "llm_cache.sqlite"))
        cache = os.path.join(sdir, "llm_cache.sqlite")
        os.makedirs(os.path.join(sdir, "lcmlog"), exist_ok=True)
    try:
        return run_stack(args, build, state, sdir, out, cache, chaos)
    finally:
        if disk:
            disk.unmount()


def run_stack(args, build, state, sdir, out, cache, chaos):
    households = make_households(args, build, os.path.join(state, "households"))
    tasks = make_tasks(args, households)
    cfg = os.path.join(state, "soak.yaml")
    write_overlay(cfg, cache)
    flood = [] if not args.flood else (FLOOD_CHANNELS if args.flood == "all" else args.flood.split(","))
    for ch in flood:
        if ch not in FLOOD_CHANNELS:
            log("--flood: unknown channel %s (one of %s, or all)" % (ch, ",".join(FLOOD_CHANNELS)))
            return 2
    plan = {"build": build, "state": state, "sdir": sdir, "out": out, "tasks": tasks, "flood": flood,
            "flood_s": args.flood_s, "flood_after": args.flood_after, "seed": args.seed,
            "sample_period_s": args.sample_period_s, "task_timeout_s": args.task_timeout_s,
            "baseline_task": args.baseline_task, "status_file": os.path.join(state, "run", "soak.status.json"),
            "launch_log": os.path.join(out, "launch.log"),
            "lcmlog": os.path.join(sdir, "lcmlog", "run.lcmlog.0"),  # --rotate writes FILE.0
            "chaos": chaos, "disk": sdir if sdir != state else None}
    plan_path = os.path.join(state, "plan.json")
    with open(plan_path, "w") as f:
        json.dump(plan, f, indent=1)
    launch = os.path.join(state, "soak.launch.yaml")
    write_launch(os.path.join(ROOT, "config/launch/sim.yaml"), launch, sdir, out, plan_path, args.logger_split_mb)
    env = dict(os.environ, COCO_CONFIG=os.path.join(ROOT, "config/bench.yaml") + ":" + cfg, COCO_METHOD=args.method, COCO_STATE=sdir,
               COCO_SCENARIO=households[0], COCO_BUILD_DIR=build)
    log("%d tasks over %d households, flood %s; logs in %s" % (len(tasks), len(households),
        ",".join(flood) or "off", plan["launch_log"]))
    t0 = time.time()
    with open(plan["launch_log"], "w") as lf:
        sup = subprocess.Popen([os.path.join(ROOT, "scripts/coco-launch"), launch, "--isolated",
                                "--build-dir", build, "--status-file", plan["status_file"]],
                               stdout=lf, stderr=subprocess.STDOUT, env=env, cwd=ROOT)
        # A stop of the soak (SIGTERM, SIGINT, SIGHUP) is a stop of its stack: the signal goes
        # on to the supervisor, which stops every process and leaves the namespace, and the
        # soak waits for it (so that the state disk is unmounted after the stack is gone, and
        # the driver writes the summary of the tasks done so far).
        stopping = []

        def forward(signum, _frame):
            if not stopping:
                log("%s: stopping the stack (coco-launch pid %d)" % (signal.Signals(signum).name, sup.pid))
            stopping.append(signum)
            sup.send_signal(signum)
        for s in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
            signal.signal(s, forward)
        code = sup.wait()
        if stopping:
            log("stopped by %s after %.0f s" % (signal.Signals(stopping[0]).name, time.time() - t0))
            code = 128 + stopping[0]
    summary_path = os.path.join(out, "summary.txt")
    if not os.path.exists(summary_path):
        log("no summary (coco-launch exit %d, %.0f s); last lines of %s:" % (code, time.time() - t0, plan["launch_log"]))
        sys.stderr.write("".join(open(plan["launch_log"]).readlines()[-30:]))
        return code or 1
    lines = open(summary_path).read().splitlines()
    chaos_line = next((ln for ln in lines if ln.startswith("chaos: ")), None)
    for line in lines[1:]:
        if line != chaos_line:
            log(line)
    vpy = os.path.join(ROOT, ".venv", "bin", "python")
    plots = os.path.join(ROOT, "scripts", "plots", "coco_plots.py")
    if os.access(vpy, os.X_OK) and os.path.exists(plots):
        r = subprocess.run([vpy, plots, "--quiet", "soak", out, "--out", os.path.join(out, "soak")],
                           stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        log("plot: %s" % (os.path.join(out, "soak.png") if r.returncode == 0 else "failed: " + r.stderr.strip()[-300:]))
    log("wall %.0f s; CSVs in %s" % (time.time() - t0, out))
    print(lines[0], flush=True)
    if chaos_line:
        print(chaos_line, flush=True)
    return code


# ---------------------------------------------------------------------------------------
# drive: inside the namespace


def cmd_drive(args):
    with open(args.plan) as f:
        plan = json.load(f)
    signal.signal(signal.SIGTERM, lambda *a: sys.exit(143))
    return Driver(plan).main()


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="the whole soak (scripts/soak.sh)")
    r.add_argument("--tasks", type=int, default=30, help="tasks to send (default 30)")
    r.add_argument("--households", type=int, default=20, help="generated households, cycled (default 20)")
    r.add_argument("--targets-per-household", type=int, default=3, help="targets per household (default 3)")
    r.add_argument("--layouts", default="4r8s,6r12s", help="generator layouts, cycled (default 4r8s,6r12s)")
    r.add_argument("--seed", type=int, default=1, help="seed of households, targets and floods (default 1)")
    r.add_argument("--method", default="mcqa_comodel", help="estimator method (default mcqa_comodel)")
    r.add_argument("--flood", default="", help="load mode: comma list of channels, or 'all' (default off)")
    r.add_argument("--flood-s", type=float, default=5.0, help="seconds of flood per channel (default 5)")
    r.add_argument("--flood-after", type=int, default=2, help="first flood starts with this task (default 2)")
    r.add_argument("--sample-period-s", type=float, default=5.0, help="sampling period [s] (default 5)")
    r.add_argument("--task-timeout-s", type=float, default=300.0, help="coco_run_task --timeout-s (default 300)")
    r.add_argument("--baseline-task", type=int, default=20, help="growth is measured from after this task (20)")
    r.add_argument("--logger-split-mb", type=float, default=32.0, help="lcm-logger file size before rotating (32)")
    coco_chaos.add_args(r)
    r.add_argument("--housekeep", default=os.path.join(ROOT, "..", "shared", "housekeep", "housekeep_rankings.csv"))
    r.add_argument("--splits", default=os.path.join(ROOT, "..", "shared", "housekeep", "splits.yaml"))
    r.add_argument("--state", help="state folder (default BUILD/state/soak)")
    r.add_argument("--out", help="CSV/plot folder (default BUILD/artifacts/soak)")
    d = sub.add_parser("drive", help="the launch set's oneshot (inside the namespace)")
    d.add_argument("--plan", required=True)
    args = ap.parse_args()
    if args.cmd == "run":
        if args.tasks < 1 or args.households < 1 or args.targets_per_household < 1:
            ap.error("--tasks, --households and --targets-per-household must be >= 1")
        return cmd_run(args)
    return cmd_drive(args)


if __name__ == "__main__":
    sys.exit(main())
