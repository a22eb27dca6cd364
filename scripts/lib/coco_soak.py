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
import argparse
import csv
import json
import os
import random
import re
import shutil
import signal
import struct
import subprocess
import sys
import threading
import time

import coco_chaos

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CLK_TCK = os.sysconf("SC_CLK_TCK")
# Every channel the stack subscribes to (coco_flood --channel takes these).
FLOOD_CHANNELS = ["COCO_OBSERVATION", "COCO_BELIEF", "COCO_PLAN_REQUEST", "COCO_PLAN",
                  "COCO_ACTION_CMD", "COCO_ACTION_STATUS", "COCO_ROBOT_STATE", "COCO_WORLD",
                  "COCO_TASK", "COCO_LLM_REQUEST", "COCO_LLM_REPLY"]


def log(msg):
    print("soak: " + msg, file=sys.stderr, flush=True)


def p99(values):
    if not values:
        return float("nan")
    v = sorted(values)
    return v[min(len(v) - 1, int(round(0.99 * (len(v) - 1))))]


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
        code = subprocess.call([os.path.join(ROOT, "scripts/coco-launch"), launch, "--isolated",
                                "--build-dir", build, "--status-file", plan["status_file"]],
                               stdout=lf, stderr=subprocess.STDOUT, env=env, cwd=ROOT)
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


class LcmLogReader:
    """Follows lcm-logger's file (also across --rotate renames) and keeps what the soak needs:
    per-channel counts, observation/belief times by command id, plan request/plan times by id."""

    SYNC = 0xEDA1DA01

    def __init__(self, path):
        self.path = path
        self.f = None
        self.ino = None
        self.buf = b""
        self.counts = {}
        self.obs = {}      # command_id -> observation utime
        self.belief = {}   # command_id -> first belief utime with that last_command_id
        self.preq = {}     # request_id -> first plan request utime
        self.plan = {}     # request_id -> first plan utime
        self.memory = (0, 0, 0)  # the newest COCO_MEMORY: (utime, entries, bytes)
        self.lock = threading.Lock()

    def _open(self):
        try:
            st = os.stat(self.path)
        except FileNotFoundError:
            return False
        if self.ino != st.st_ino:
            if self.f:
                self._read_all()  # the rest of the rotated file first
                self.f.close()
            self.f = open(self.path, "rb")
            self.ino = st.st_ino
            self.buf = b""
        return True

    def poll(self):
        if self._open():
            self._read_all()

    def _read_all(self):
        while True:
            chunk = self.f.read(1 << 20)
            if not chunk:
                return
            self.buf += chunk
            self._parse()

    def _parse(self):
        b = self.buf
        pos = 0
        n = len(b)
        with self.lock:
            while n - pos >= 28:
                sync, _, _, clen, dlen = struct.unpack_from(">IQQII", b, pos)
                if sync != self.SYNC:  # resynchronise
                    nxt = b.find(b"\xed\xa1\xda\x01", pos + 1)
                    if nxt < 0:
                        pos = n - 3
                        break
                    pos = nxt
                    continue
                if n - pos < 28 + clen + dlen:
                    break
                ch = b[pos + 28:pos + 28 + clen].decode("latin-1")
                d = b[pos + 28 + clen:pos + 28 + clen + dlen]
                self.counts[ch] = self.counts.get(ch, 0) + 1
                try:
                    self._note(ch, d)
                except struct.error:
                    pass  # a flood's truncated copy
                pos += 28 + clen + dlen
        self.buf = b[pos:]

    def _note(self, ch, d):
        # Every message: 8-byte fingerprint, int64 utime first; fingerprints are checked by
        # the channel's first real message (floods send other types too).
        if ch == "COCO_OBSERVATION":
            fp, ut, cid = struct.unpack_from(">qqq", d, 0)
            if self._fp(ch, fp) and cid > 0:
                self.obs.setdefault(cid, ut)
        elif ch == "COCO_BELIEF":
            fp, ut, _seq, slen = struct.unpack_from(">qqqi", d, 0)
            if not self._fp(ch, fp) or slen < 0 or slen > 256:
                return
            (cid,) = struct.unpack_from(">q", d, 28 + slen)
            if cid > 0:
                self.belief.setdefault(cid, ut)
        elif ch == "COCO_MEMORY":  # memory_t: utime, layout (string), entries, bytes
            fp, ut, slen = struct.unpack_from(">qqi", d, 0)
            if not self._fp(ch, fp) or slen < 0 or slen > 4096:
                return
            entries, nbytes = struct.unpack_from(">iq", d, 20 + slen)
            if ut >= self.memory[0]:
                self.memory = (ut, entries, nbytes)
        elif ch in ("COCO_PLAN_REQUEST", "COCO_PLAN"):
            fp, ut, rid = struct.unpack_from(">qqq", d, 0)
            if self._fp(ch, fp) and rid > 0:
                (self.preq if ch == "COCO_PLAN_REQUEST" else self.plan).setdefault(rid, ut)

    _fps = {}

    def _fp(self, ch, fp):
        return self._fps.setdefault(ch, fp) == fp

    def latencies(self, t_from_us, t_to_us):
        """Belief (observation -> belief) and plan (request -> plan) latencies [ms] of the
        messages sent in [t_from_us, t_to_us)."""
        with self.lock:
            b = [(self.belief[c] - u) / 1000.0 for c, u in self.obs.items()
                 if t_from_us <= u < t_to_us and c in self.belief]
            p = [(self.plan[r] - u) / 1000.0 for r, u in self.preq.items()
                 if t_from_us <= u < t_to_us and r in self.plan]
        return b, p


def proc_group_stats(pgid):
    """RSS [kB], fds, threads, CPU [s] summed over the process group (the model servers are
    a shell and its children)."""
    rss = fds = threads = 0
    cpu = 0.0
    pids = []
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % d) as f:
                st = f.read()
            fields = st[st.rfind(")") + 2:].split()
            if int(fields[2]) != pgid:  # field 5: pgrp
                continue
            cpu += (int(fields[11]) + int(fields[12])) / CLK_TCK
            threads += int(fields[17])
            with open("/proc/%s/status" % d) as f:
                for line in f:
                    if line.startswith("VmRSS:"):
                        rss += int(line.split()[1])
            fds += len(os.listdir("/proc/%s/fd" % d))
            pids.append(int(d))
        except (FileNotFoundError, ProcessLookupError, PermissionError, IndexError, ValueError):
            continue
    return {"rss_kb": rss, "fds": fds, "threads": threads, "cpu_s": cpu, "pids": len(pids)}


def dir_bytes(path):
    total = 0
    for dp, _, files in os.walk(path):
        for f in files:
            try:
                total += os.path.getsize(os.path.join(dp, f))
            except FileNotFoundError:
                pass
    return total


def disk_usage(plan):
    state = plan.get("sdir", plan["state"])
    cache = sum(os.path.getsize(os.path.join(state, f)) for f in os.listdir(state)
                if f.startswith("llm_cache.sqlite"))
    snaps = sum(os.path.getsize(os.path.join(state, f)) for f in os.listdir(state)
                if f.startswith("estimator.snapshot") or f.startswith("executor.json"))
    lcmlog = dir_bytes(os.path.join(state, "lcmlog"))
    launch_log = os.path.getsize(plan["launch_log"]) if os.path.exists(plan["launch_log"]) else 0
    return {"cache_bytes": cache, "snapshot_bytes": snaps, "lcmlog_bytes": lcmlog,
            "launch_log_bytes": launch_log}


class Driver:
    def __init__(self, plan):
        self.plan = plan
        self.out = plan["out"]
        self.reader = LcmLogReader(plan["lcmlog"])
        self.tasks_done = 0
        self.flooding = ""
        self.stop = threading.Event()
        self.samples = []     # rows of samples.csv
        self.rates = []       # rows of rates.csv
        self.disk = []        # rows of disk.csv
        self.t0 = time.time()
        self.last_counts = {}
        self.last_t = time.time()
        self.lock = threading.Lock()
        self.chaos = coco_chaos.Chaos(plan, self.status, self.out) if plan.get("chaos") else None

    def status(self):
        try:
            with open(self.plan["status_file"]) as f:
                return json.load(f)
        except (FileNotFoundError, json.JSONDecodeError):
            return None

    def sample(self, why):
        st = self.status()
        if not st:
            return
        now = time.time()
        self.reader.poll()
        with self.lock:
            t = round(now - self.t0, 2)
            for p in st["processes"]:
                if p["name"] == "soak" or not p.get("pgid") or p["state"] not in ("running", "starting"):
                    continue
                s = proc_group_stats(p["pgid"])
                self.samples.append({"t_s": t, "wall_us": int(now * 1e6), "tasks_done": self.tasks_done, "why": why,
                                     "flood": self.flooding, "process": p["name"], "pid": p["pid"],
                                     "restarts": p["restarts"], **s})
            dt = max(1e-6, now - self.last_t)
            with self.reader.lock:
                counts = dict(self.reader.counts)
            for ch, c in sorted(counts.items()):
                self.rates.append({"t_s": t, "tasks_done": self.tasks_done, "flood": self.flooding,
                                   "channel": ch, "hz": round((c - self.last_counts.get(ch, 0)) / dt, 2)})
            self.last_counts, self.last_t = counts, now
            self.disk.append({"t_s": t, "tasks_done": self.tasks_done, **disk_usage(self.plan)})

    def sampler(self):
        while not self.stop.wait(self.plan["sample_period_s"]):
            try:
                self.sample("period")
            except Exception as e:  # a sampler must never stop the soak
                log("sample failed: %s" % e)

    def wait_ready(self):
        for _ in range(600):
            st = self.status()
            if st and all(p["state"] == "running" for p in st["processes"] if p["name"] != "soak"):
                return st
            time.sleep(0.5)
        raise SystemExit("soak: the stack did not become ready")

    def run_task(self, t):
        ep = "soak-%04d" % t["index"]
        cmd = [os.path.join(self.plan["build"], "bin", "coco_run_task"), "--layout", t["household"],
               "--load-layout", "--target", t["target"], "--goal", t["goal"], "--episode-id", ep,
               "--artifacts", "", "--timeout-s", str(self.plan["task_timeout_s"])]
        start = time.time()
        try:
            # coco_run_task bounds itself (--timeout-s); past that plus a minute it hangs.
            r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                               timeout=self.plan["task_timeout_s"] + 60)
        except subprocess.TimeoutExpired as e:
            out = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
            r = subprocess.CompletedProcess(cmd, -9, out + "\nHANG: no end %.0f s after the start" % (
                self.plan["task_timeout_s"] + 60))
        end = time.time()
        m = re.search(r"episode: success=(\d) replans=(\d+) detects=(\d+) planning_s=([\d.]+)", r.stdout)
        row = {"task": t["index"], "episode": ep, "household": os.path.basename(t["household"]),
               "target": t["target"], "goal": t["goal"], "exit": r.returncode,
               "success": int(bool(m and m.group(1) == "1" and r.returncode == 0)),
               "replans": m.group(2) if m else "", "detects": m.group(3) if m else "",
               "planning_s": m.group(4) if m else "", "wall_s": round(end - start, 3),
               "start_us": int(start * 1e6), "end_us": int(end * 1e6), "flood": self.flooding}
        self.reader.poll()
        with self.reader.lock:
            row["memory_entries"], row["memory_bytes"] = self.reader.memory[1], self.reader.memory[2]
        if not row["success"]:
            log("task %d FAILED (exit %d): %s" % (t["index"], r.returncode, r.stdout.strip()[-400:]))
        return row

    def flood(self, channel, seed):
        cmd = [os.path.join(self.plan["build"], "bin", "coco_flood"), "--channel", channel,
               "--duration-s", str(self.plan["flood_s"]), "--seed", str(seed)]
        return subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True)

    def main(self):
        plan = self.plan
        self.wait_ready()
        log("stack ready; %d tasks" % len(plan["tasks"]))
        threading.Thread(target=self.sampler, daemon=True).start()
        self.sample("start")
        if self.chaos:
            self.chaos.start()
        rows = []
        flood_rows = []
        try:
            return self._tasks(rows, flood_rows)
        except SystemExit:  # SIGTERM: the set is stopping (a required process gave up)
            log("stopped after %d tasks; writing what there is" % len(rows))
            if self.chaos:
                self.chaos.stop()
            self.stop.set()
            self.write(rows, flood_rows)
            raise

    def _tasks(self, rows, flood_rows):
        plan = self.plan
        floods = list(plan["flood"])
        proc = None
        flood_start = None
        for t in plan["tasks"]:
            if proc is None and floods and t["index"] >= plan["flood_after"]:
                ch = floods.pop(0)
                self.flooding = ch
                self.sample("flood_before")
                proc = self.flood(ch, plan["seed"] * 100 + len(flood_rows))
                flood_start = time.time()
                log("FLOOD on %s for %.0f s starts with task %d" % (ch, plan["flood_s"], t["index"]))
            if self.chaos:
                self.chaos.on_task_start(t["index"])
            row = self.run_task(t)
            rows.append(row)
            self.tasks_done += 1
            if self.chaos:
                self.chaos.tasks_done = self.tasks_done
            if proc is not None and proc.poll() is not None:
                fl = proc.stdout.read().strip()
                self.sample("flood_after")
                flood_rows.append({"channel": self.flooding, "line": fl, "start": flood_start,
                                   "end": time.time()})
                log("flood over: %s" % fl)
                proc, self.flooding = None, ""
            self.sample("task")
            if self.tasks_done % 10 == 0 and self.tasks_done < len(plan["tasks"]):
                self.write(rows, flood_rows)  # partial CSVs and summary, for long runs
            if self.tasks_done % 10 == 0 or self.tasks_done == len(plan["tasks"]):
                ok = sum(r["success"] for r in rows)
                log("%d/%d tasks, %d succeeded" % (self.tasks_done, len(plan["tasks"]), ok))
        while proc is not None and floods == [] and proc.poll() is None:
            time.sleep(0.2)  # a flood that outlasted the tasks
        if proc is not None:
            flood_rows.append({"channel": self.flooding, "line": proc.stdout.read().strip(),
                               "start": flood_start, "end": time.time()})
            self.flooding = ""
        time.sleep(1.0)
        if self.chaos:
            self.chaos.stop()
        self.stop.set()
        self.sample("end")
        self.write(rows, flood_rows)
        if self.chaos:  # tasks may fail under chaos (the caller bounds how many); these may not
            return 0 if rows and self.chaos_held else 1
        return 0 if rows and all(r["success"] for r in rows) else 1

    def write(self, rows, flood_rows):
        plan = self.plan
        # Latencies per task, from the messages' own timestamps (lcm-logger file).
        self.reader.poll()
        lat_rows = []
        for r in rows:
            b, p = self.reader.latencies(r["start_us"], r["end_us"])
            r["belief_updates"] = len(b)
            r["belief_p99_ms"] = round(p99(b), 2) if b else ""
            r["plan_p99_ms"] = round(p99(p), 2) if p else ""
            lat_rows += [{"task": r["task"], "kind": "belief", "ms": round(x, 3)} for x in b]
            lat_rows += [{"task": r["task"], "kind": "plan", "ms": round(x, 3)} for x in p]
        for name, data in [("tasks", rows), ("samples", self.samples), ("rates", self.rates),
                           ("disk", self.disk), ("latency", lat_rows)]:
            if not data:
                continue
            with open(os.path.join(self.out, name + ".csv"), "w", newline="") as f:
                w = csv.DictWriter(f, fieldnames=list(data[0].keys()))
                w.writeheader()
                w.writerows(data)
        n = len(rows)
        ok = sum(r["success"] for r in rows)
        # Baseline: the sample right after task `baseline_task` (20), or half-way in short runs.
        base_n = min(plan["baseline_task"], max(1, n // 2))
        by_proc = {}
        for s in self.samples:
            by_proc.setdefault(s["process"], []).append(s)
        growth, fd_growth, thread_growth, per = {}, {}, {}, []
        for name, ss in by_proc.items():
            base = next((s for s in ss if s["tasks_done"] >= base_n and s["why"] == "task"), None)
            end = [s for s in ss if s["tasks_done"] == n] or ss
            if not base:
                continue
            last = end[-1]
            mx = max(s["rss_kb"] for s in ss if s["tasks_done"] >= base_n)
            growth[name] = 100.0 * (last["rss_kb"] - base["rss_kb"]) / max(1, base["rss_kb"])
            fd_growth[name] = last["fds"] - base["fds"]
            thread_growth[name] = last["threads"] - base["threads"]
            per.append("%s rss %d -> %d kB (%+.1f %%, max %d) fds %d -> %d threads %d -> %d cpu %.0f s" % (
                name, base["rss_kb"], last["rss_kb"], growth[name], mx, base["fds"], last["fds"],
                base["threads"], last["threads"], last["cpu_s"]))
        st = self.status() or {"processes": []}
        restarts = sum(p["restarts"] for p in st["processes"])
        lat_b = [x["ms"] for x in lat_rows if x["kind"] == "belief"]
        lat_p = [x["ms"] for x in lat_rows if x["kind"] == "plan"]
        k = min(50, max(1, n // 3))
        first = [x["ms"] for x in lat_rows if x["kind"] == "belief" and x["task"] < k]
        last = [x["ms"] for x in lat_rows if x["kind"] == "belief" and x["task"] >= n - k]
        firstp = [x["ms"] for x in lat_rows if x["kind"] == "plan" and x["task"] < k]
        lastp = [x["ms"] for x in lat_rows if x["kind"] == "plan" and x["task"] >= n - k]
        # The stack's processes; the recording (lcm-logger, a tool a robot may run without) is
        # reported on its own line: its RSS follows its write backlog during floods.
        stack = {k: v for k, v in growth.items() if k != "logger"}
        max_growth = max(stack.values()) if stack else float("nan")
        max_fd = max(fd_growth.values()) if fd_growth else 0
        mem = [r.get("memory_entries", 0) for r in rows]
        mem_kb = max([r.get("memory_bytes", 0) for r in rows] or [0]) / 1024.0
        summary = ("soak: tasks=%d success=%d restarts=%d rss_growth_pct=%.1f fd_growth=%d p99_belief_ms=%.1f"
                   " memory_entries=%d memory_kb=%.1f"
                   % (n, ok, restarts, max_growth, max_fd, p99(lat_b), max(mem or [0]), mem_kb))
        d0 = self.disk[0] if self.disk else {}
        d1 = self.disk[-1] if self.disk else {}
        extra = ["latency: belief p99 first %d tasks %.1f ms, last %d tasks %.1f ms (%d updates); plan p99 %.1f ms "
                 "(first %.1f, last %.1f; %d plans)" % (k, p99(first), k, p99(last), len(lat_b), p99(lat_p),
                                                       p99(firstp), p99(lastp), len(lat_p)),
                 "disk: " + ", ".join("%s %d -> %d" % (key, d0.get(key, 0), d1.get(key, 0))
                                      for key in ["cache_bytes", "snapshot_bytes", "lcmlog_bytes",
                                                  "launch_log_bytes"])]
        extra += ["process: " + p for p in sorted(per)]
        extra.append("memory: the estimator's household memory, entries after each task: max %d in the "
                     "first %d tasks, %d in the last %d (each household starts it afresh)" % (
                         max(mem[:k] or [0]), k, max(mem[-k:] or [0]), k))
        for fr in flood_rows:
            during = [r for r in rows if r["flood"] == fr["channel"]]
            extra.append("flood %s: %d task(s) during it, %d succeeded; %s" % (
                fr["channel"], len(during), sum(r["success"] for r in during), fr["line"]))
        extra.append("failed tasks: %s" % ([r["task"] for r in rows if not r["success"]] or "none"))
        head = [summary]
        if self.chaos:
            self.chaos.write()
            threads = max([v for k, v in thread_growth.items() if k != "logger"] or [0])
            cline, cextra, self.chaos_held = coco_chaos.summarize(self.chaos, rows, st, plan["launch_log"],
                                                                  max_growth, max_fd, threads)
            head.append(cline)
            extra += cextra
        with open(os.path.join(self.out, "summary.txt"), "w") as f:
            f.write("\n".join(head + extra) + "\n")
        for line in head + extra:
            log(line)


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
