"""Chaos: the injector (inside the namespace, the soak's `drive`, as root). `Chaos` sets up
netfilter and coco_netem, then on its own thread kills, pauses, fills the state disk and
changes the network as the plan says, and logs every fault (faults.csv); see coco_chaos.py."""
import csv
import os
import random
import signal
import subprocess
import threading
import time

from coco_chaos_common import NET_KEYS, STATE_FILES, log
from coco_soak_proc import pgroup_stat_lines
from coco_chaos_state import _cbor_item, check_estimator_snapshot, check_executor_state, leftover_tmp


def _pgroup_members(pgid):
    """(pid, command name) of every live process in process group `pgid`, by pid."""
    return sorted((pid, st[st.find("(") + 1:st.rfind(")")]) for pid, st in pgroup_stat_lines(pgid))


class Chaos:
    def __init__(self, plan, status_fn, out):
        self.c = plan["chaos"]
        self.disk = plan.get("disk")
        self.state_dir = plan.get("sdir") or self.disk or ""
        self.status = status_fn
        self.out = out
        self.rng = random.Random(self.c["seed"] * 7919 + 37)
        self.t0 = time.time()
        self.rows = []            # faults.csv
        self.lock = threading.Lock()
        self.stop_ev = threading.Event()
        self.netem = None
        self.netem_line = ""
        self.tasks_done = 0
        self.net_now = dict(self.c["net"])
        self.drop_pkts = self.pass_pkts = 0        # counters of replaced rules, summed
        self.loss_by_phase = []  # (label, dropped, passed)
        self.paused = {}          # pgid -> (name, resume at)
        self.disk_state = "off"   # off | full | freed
        self.disk_until = 0.0
        self.disk_filled = 0
        self.state_problems = []  # whole-file checks that failed
        self.kills = self.pauses = 0
        self.thread = None

    # -- fault log
    def note(self, kind, target="", pid="", detail=""):
        t = time.time()
        row = {"t_s": round(t - self.t0, 3), "wall_us": int(t * 1e6), "tasks_done": self.tasks_done,
               "kind": kind, "target": target, "pid": pid, "detail": detail}
        with self.lock:
            self.rows.append(row)
        log("%s %s %s %s" % (kind, target, pid, detail))

    # -- network
    def _ipt(self, *a):
        r = subprocess.run(["iptables", "-w"] + list(a), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            raise RuntimeError("iptables %s: %s" % (" ".join(a), r.stderr.strip()))
        return r.stdout

    def _loss_rule(self, pct):
        p = max(0.0, min(1.0, pct / 100.0))
        return ["INPUT", "-i", "lo", "-m", "statistic", "--mode", "random", "--probability", "%.6f" % p, "-j", "DROP"]

    def counters(self):
        """(dropped, passed) packets of the current rules."""
        out = self._ipt("-L", "INPUT", "-v", "-x", "-n")
        drop = qd = 0
        for ln in out.splitlines():
            f = ln.split()
            if len(f) > 2 and f[0].isdigit():
                if f[2] == "DROP":
                    drop = int(f[0])
                elif f[2] == "NFQUEUE":
                    qd = int(f[0])
        return drop, qd

    def loss_totals(self):
        d, p = self.counters()
        return self.drop_pkts + d, self.pass_pkts + p

    def start_network(self):
        self._ipt("-A", *self._loss_rule(self.net_now["loss_pct"]))
        self._ipt("-A", "INPUT", "-i", "lo", "-j", "NFQUEUE", "--queue-num", "0", "--queue-bypass")
        n = self.net_now
        self.netem = subprocess.Popen(
            [self.c["netem"], "--queue", "0", "--delay-ms", str(n["delay_ms"]), "--jitter-ms", str(n["jitter_ms"]),
             "--duplicate-pct", str(n["duplicate_pct"]), "--reorder-pct", str(n["reorder_pct"]),
             "--seed", str(self.c["seed"]), "--stats-period-s", "5"],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
            # The network, not a process of the loaded robot: a busy CPU must not lengthen
            # the delays (at a load of 7-12 on 2 cores the mean was 72 ms for 50 asked).
            preexec_fn=lambda: os.nice(-10))
        threading.Thread(target=self._read_netem, daemon=True).start()
        self.note("net", "lo", self.netem.pid, " ".join("%s=%g" % kv for kv in n.items()))

    def _read_netem(self):
        for line in self.netem.stdout:
            self.netem_line = line.strip()

    def set_net(self, net, why):
        new = dict(self.net_now, **net)
        if new["loss_pct"] != self.net_now["loss_pct"]:
            d, p = self.counters()  # -R zeroes the rule's counters: keep them
            self.loss_by_phase.append((self.phase_label(), self.drop_pkts + d, self.pass_pkts + p))
            self.drop_pkts += d
            self.pass_pkts += p
            self._ipt("-R", *self._loss_rule(new["loss_pct"])[:1], "1", *self._loss_rule(new["loss_pct"])[1:])
            self._ipt("-Z", "INPUT", "2")
        em = {k: new[k] for k in NET_KEYS if k != "loss_pct"}
        if self.netem and self.netem.poll() is None:
            self.netem.stdin.write(" ".join("%s=%g" % kv for kv in em.items()) + "\n")
            self.netem.stdin.flush()
        self.net_now = new
        self.note("net", "lo", "", why + ": " + " ".join("%s=%g" % kv for kv in new.items()))

    def phase_label(self):
        return " ".join("%s=%g" % kv for kv in self.net_now.items())

    def stop_network(self):
        if self.netem and self.netem.poll() is None:
            self.netem.send_signal(signal.SIGTERM)
            try:
                self.netem.wait(10)
            except subprocess.TimeoutExpired:
                self.netem.kill()
        try:
            d, p = self.counters()
            self.loss_by_phase.append((self.phase_label(), self.drop_pkts + d, self.pass_pkts + p))
            self._ipt("-F", "INPUT")
        except RuntimeError as e:
            log(str(e))
        self.note("net_end", "lo", "", self.netem_line)

    # -- processes
    def _running(self, names):
        st = self.status() or {"processes": []}
        return [p for p in st["processes"] if p["name"] in names and p["state"] == "running" and p.get("pgid")]

    def holds_state(self, name):
        """Whether NAME has state a restart must restore: the estimator a belief in its
        snapshot (not only household memory), the executor an episode file."""
        path = os.path.join(self.state_dir, STATE_FILES[name])
        if name == "executor":
            return os.path.exists(path)
        try:
            with open(path, "rb") as f:
                v, _ = _cbor_item(f.read(), 0)
        except (OSError, ValueError):
            return False
        return isinstance(v, dict) and v.get("belief") is not None

    def kill_one(self, names=None):
        procs = self._running(names or self.c["kill_targets"])
        if not procs:
            self.note("kill_skipped", "", "", "no target running")
            return
        p = self.rng.choice(procs)
        members = _pgroup_members(p["pgid"]) or [(p["pid"], "?")]
        pid, comm = self.rng.choice(members)
        try:
            os.kill(pid, signal.SIGKILL)
            self.kills += 1
            self.note("kill", p["name"], pid, "SIGKILL %s (group %d of %d)" % (comm, p["pgid"], len(members)))
        except ProcessLookupError:
            self.note("kill_skipped", p["name"], pid, "gone")

    def pause_one(self):
        procs = [p for p in self._running(self.c["pause_targets"]) if p["pgid"] not in self.paused]
        if not procs:
            return
        p = self.rng.choice(procs)
        try:
            os.killpg(p["pgid"], signal.SIGSTOP)
        except ProcessLookupError:
            return
        self.pauses += 1
        self.paused[p["pgid"]] = (p["name"], time.time() + self.c["pause_s"])
        self.note("pause", p["name"], p["pid"], "SIGSTOP group %d for %g s" % (p["pgid"], self.c["pause_s"]))

    def resume_due(self, force=False):
        now = time.time()
        for pgid, (name, at) in list(self.paused.items()):
            if force or now >= at:
                try:
                    os.killpg(pgid, signal.SIGCONT)
                    self.note("resume", name, pgid, "SIGCONT")
                except ProcessLookupError:
                    self.note("resume", name, pgid, "group gone (killed while paused)")
                del self.paused[pgid]

    # -- disk
    def on_task_start(self, index):
        if index == self.c["disk_full_at_task"] and self.disk and self.disk_state == "off":
            self.fill_disk()

    def _filler(self):
        return os.path.join(self.disk, "filler.bin")

    def fill_disk(self):
        st = os.statvfs(self.disk)
        free = st.f_bavail * st.f_frsize
        self.disk_filled += self._top_up(4 << 20) + self._top_up(4096)
        self.disk_state = "full"
        self.disk_until = time.time() + self.c["disk_full_s"]
        st = os.statvfs(self.disk)
        self.note("disk_full", self.disk, "", "filled %d bytes (free before %d, after %d), for %g s" % (
            self.disk_filled, free, st.f_bavail * st.f_frsize, self.c["disk_full_s"]))
        for name in self.c.get("disk_full_kill", []):
            self.kill_one([name])  # it must come back up on the full disk

    def _top_up(self, chunk):
        n = 0
        try:
            with open(self._filler(), "ab", buffering=0) as f:
                block = b"\0" * chunk
                while True:
                    n += f.write(block)
        except OSError:
            pass
        return n

    def free_disk(self):
        try:
            os.remove(self._filler())
        except FileNotFoundError:
            pass
        self.disk_state = "freed"
        self.note("disk_free", self.disk, "", "filler removed after %g s (%d bytes topped up in all)" % (
            self.c["disk_full_s"], self.disk_filled))
        self.check_state_files("after the full disk")

    def check_state_files(self, when):
        if not self.disk:
            return
        for problem in (check_estimator_snapshot(os.path.join(self.disk, "estimator.snapshot")),
                        check_executor_state(os.path.join(self.disk, "executor.json"))):
            if problem:
                self.state_problems.append(problem)
                self.note("check_failed", "", "", "%s: %s" % (when, problem))
        tmp = leftover_tmp(self.disk)
        self.note("check", self.disk, "", "%s: snapshot and episode state whole; temporary files left: %s" % (
            when, ",".join(tmp) or "none"))
        return tmp

    # -- the loop
    def start(self):
        self.start_network()
        self.thread = threading.Thread(target=self._loop, daemon=True)
        self.thread.start()

    def _next(self, mean):
        return time.time() + self.rng.expovariate(1.0 / mean) if mean > 0 else float("inf")

    def _loop(self):
        c = self.c
        begin = self.t0 + c["start_s"]
        next_kill = max(begin, time.time()) + (self.rng.expovariate(1.0 / c["kill_every_s"]) if c["kill_every_s"] > 0 else float("inf"))
        next_pause = max(begin, time.time()) + (self.rng.expovariate(1.0 / c["pause_every_s"]) if c["pause_every_s"] > 0 else float("inf"))
        phases = sorted(c["phases"], key=lambda p: p["at_s"])
        kill_at = list(c.get("kill_at", []))
        deferred = False
        active = None
        base = dict(c["net"])
        while not self.stop_ev.wait(0.2):
            try:
                now = time.time()
                el = now - self.t0
                if active is None and phases and el >= phases[0]["at_s"]:
                    active = phases.pop(0)
                    self.set_net(active["net"], "phase for %g s" % active["dur_s"])
                elif active is not None and el >= active["at_s"] + active["dur_s"]:
                    active = None
                    self.set_net(base, "phase over")
                if now >= next_kill:
                    self.kill_one()
                    next_kill = self._next(c["kill_every_s"])
                while kill_at and el >= kill_at[0][0]:
                    _, name, with_state = kill_at[0]
                    if with_state and not self.holds_state(name):
                        if not deferred:
                            deferred = True
                            self.note("kill_deferred", name, "", "no state to lose yet: the kill waits for it")
                        break
                    deferred = False
                    kill_at.pop(0)
                    self.kill_one([name])
                if now >= next_pause:
                    self.pause_one()
                    next_pause = self._next(c["pause_every_s"])
                self.resume_due()
                if self.disk_state == "full":
                    if now >= self.disk_until:
                        self.free_disk()
                    else:
                        self.disk_filled += self._top_up(4096)
            except Exception as e:  # the injector must not stop the soak
                log("injector error: %s" % e)

    def stop(self):
        if self.stop_ev.is_set():
            return
        self.stop_ev.set()
        if self.thread:
            self.thread.join(10)
        self.resume_due(force=True)
        if self.disk_state == "full":
            self.free_disk()
        self.stop_network()

    def write(self):
        with self.lock:
            rows = list(self.rows)
        if rows:
            with open(os.path.join(self.out, "faults.csv"), "w", newline="") as f:
                w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
                w.writeheader()
                w.writerows(rows)
