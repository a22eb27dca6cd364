"""The soak's `drive` (the launch set's oneshot, inside the namespace): `Driver` sends the
tasks, runs the floods, samples the processes, runs the chaos (coco_chaos) if asked, and
writes the CSVs and the summary (see coco_soak.py)."""
import csv
import json
import os
import re
import subprocess
import threading
import time

import coco_chaos
from coco_soak_common import log, p99
from coco_soak_lcmlog import LcmLogReader
from coco_soak_proc import disk_usage, proc_group_stats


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
