"""Chaos for the soak (scripts/soak.sh --chaos): a bad network, random kills, pauses and a full
disk, injected at seeded random times while the soak's tasks run; each fault logged in
faults.csv; what must hold checked at the end (docs/reliability.md, "Chaos").

Outside the namespace (`run`): `add_args` adds the options, `plan_from_args` validates them
into the plan's "chaos" dict, `StateDisk` mounts the small state disk (a tmpfs) before the
stack starts and unmounts it after. Inside the namespace (the soak's `drive`, as root),
`Chaos` sets up netfilter on the namespace's loopback (the kernel has no netem qdisc):

    iptables -A INPUT -i lo -m statistic --mode random --probability LOSS -j DROP
    iptables -A INPUT -i lo -j NFQUEUE --queue-num 0 --queue-bypass   (coco_netem serves it)

so every datagram (LCM multicast, and the TCP to the model servers) is dropped with LOSS,
then delayed, duplicated and reordered by coco_netem (modules/transport/tools/coco_netem.cpp)
before any socket of the namespace gets it. Then, on its own thread: SIGKILL of a random
member of a random stack process (Poisson, --kill-every-s), SIGSTOP/SIGCONT of a random
process for --pause-s (Poisson, --pause-every-s), the state disk filled for --disk-full-s
from task --disk-full-at-task on (topped up every 0.5 s, like a log that keeps growing), and
network phases (--net-phase AT_S:DUR_S:key=value,...). `check_log` reads the supervisor's log
afterwards: what was restored after every kill against what had been published before it.
"""
import csv
import json
import os
import random
import re
import signal
import subprocess
import sys
import threading
import time

STACK = ["logger", "models", "gateway", "sim", "estimator", "planner", "executor"]
# The state a process restores after a restart, in the stack's state folder.
STATE_FILES = {"estimator": "estimator.snapshot", "executor": "executor.json"}
NET_KEYS = ("loss_pct", "delay_ms", "jitter_ms", "duplicate_pct", "reorder_pct")


def log(msg):
    print("chaos: " + msg, file=sys.stderr, flush=True)


# ---------------------------------------------------------------------------------------
# options (outside the namespace)


def add_args(r):
    g = r.add_argument_group("chaos (--chaos; root; docs/reliability.md)")
    g.add_argument("--chaos", action="store_true", help="inject the faults below while tasks run")
    g.add_argument("--loss-pct", type=float, default=10.0, help="packet loss for the whole run [%%] (10)")
    g.add_argument("--delay-ms", type=float, default=50.0, help="mean one-way delay [ms] (50)")
    g.add_argument("--jitter-ms", type=float, default=20.0, help="delay is uniform in delay +- jitter [ms] (20)")
    g.add_argument("--duplicate-pct", type=float, default=1.0, help="duplicated packets [%%] (1)")
    g.add_argument("--reorder-pct", type=float, default=1.0, help="packets sent ahead of their flow [%%] (1)")
    g.add_argument("--net-phase", action="append", default=[],
                   help="AT_S:DUR_S:key=value,... network settings for a while, e.g. 600:300:loss_pct=30")
    g.add_argument("--kill-every-s", type=float, default=60.0, help="mean time between SIGKILLs [s] (60; 0 = none)")
    g.add_argument("--kill-targets", default=",".join(STACK), help="processes to kill (default: the whole stack)")
    g.add_argument("--kill-at", action="append", default=[],
                   help="AT_S:PROCESS[:with-state] a SIGKILL at a set time (after the stack is up), e.g. "
                        "20:estimator; with-state defers it until the process has state to lose (the "
                        "estimator a belief in its snapshot, the executor an episode file), so that the "
                        "restart has something to restore whatever the machine's speed")
    g.add_argument("--pause-every-s", type=float, default=0.0, help="mean time between SIGSTOP pauses [s] (0 = none)")
    g.add_argument("--pause-s", type=float, default=25.0, help="length of a pause [s] (25: above the heartbeat timeout)")
    g.add_argument("--pause-targets", default="gateway,sim,estimator,planner,executor", help="processes to pause")
    g.add_argument("--disk-mb", type=float, default=0.0,
                   help="state disk: a tmpfs of the LLM cache's size plus this many MB (0 = no disk faults)")
    g.add_argument("--disk-full-at-task", type=int, default=-1, help="fill the state disk when this task starts (-1: the middle)")
    g.add_argument("--disk-full-s", type=float, default=120.0, help="how long the disk stays full [s] (120)")
    g.add_argument("--disk-full-kill", default="",
                   help="PROCESS,...: SIGKILL these once the disk is full (they restart on a full disk)")
    g.add_argument("--chaos-start-s", type=float, default=0.0, help="no kill or pause before this many seconds (0)")


def _net(args):
    return {"loss_pct": args.loss_pct, "delay_ms": args.delay_ms, "jitter_ms": args.jitter_ms,
            "duplicate_pct": args.duplicate_pct, "reorder_pct": args.reorder_pct}


def parse_phase(text):
    m = re.match(r"^([0-9.]+):([0-9.]+):(.+)$", text)
    if not m:
        raise ValueError("--net-phase %r: expected AT_S:DUR_S:key=value,..." % text)
    kv = {}
    for item in m.group(3).split(","):
        k, _, v = item.partition("=")
        if k not in NET_KEYS:
            raise ValueError("--net-phase %r: unknown key %r (one of %s)" % (text, k, ", ".join(NET_KEYS)))
        try:
            kv[k] = float(v)
        except ValueError:
            raise ValueError("--net-phase %r: %s=%r is not a number" % (text, k, v))
    return {"at_s": float(m.group(1)), "dur_s": float(m.group(2)), "net": kv}


def plan_from_args(args, build):
    """The plan's "chaos" dict, or None without --chaos. Raises ValueError naming the option."""
    if not args.chaos:
        return None
    if os.geteuid() != 0:
        raise ValueError("--chaos needs root (netfilter in the namespace, SIGSTOP, the tmpfs)")
    netem = os.path.join(build, "bin", "coco_netem")
    if not os.access(netem, os.X_OK):
        raise ValueError("%s missing: apt-get install iptables libnetfilter-queue-dev (scripts/apt-packages.txt),"
                         " then re-run cmake and ninja coco_netem" % netem)
    for prog in ("iptables",):
        if not any(os.access(os.path.join(d, prog), os.X_OK) for d in ("/usr/sbin", "/sbin", "/usr/bin")):
            raise ValueError("%s missing: apt-get install iptables (scripts/apt-packages.txt)" % prog)
    net = _net(args)
    for k, v in net.items():
        if v < 0 or (k.endswith("_pct") and v > 100):
            raise ValueError("--%s %g: out of range" % (k.replace("_", "-"), v))
    kill_targets = [t for t in args.kill_targets.split(",") if t]
    pause_targets = [t for t in args.pause_targets.split(",") if t]
    for t in kill_targets + pause_targets:
        if t not in STACK:
            raise ValueError("--kill-targets/--pause-targets: unknown process %r (one of %s)" % (t, ",".join(STACK)))
    kill_at = []
    for k in args.kill_at:
        parts = k.split(":")
        try:
            if len(parts) not in (2, 3):
                raise ValueError
            t, name = float(parts[0]), parts[1]
        except ValueError:
            raise ValueError("--kill-at %r: expected AT_S:PROCESS[:with-state]" % k)
        if name not in STACK:
            raise ValueError("--kill-at %r: unknown process %r (one of %s)" % (k, name, ",".join(STACK)))
        with_state = len(parts) == 3
        if with_state and parts[2] != "with-state":
            raise ValueError("--kill-at %r: unknown condition %r (with-state)" % (k, parts[2]))
        if with_state and name not in STATE_FILES:
            raise ValueError("--kill-at %r: %s keeps no state (with-state is for %s)" % (
                k, name, ",".join(sorted(STATE_FILES))))
        kill_at.append((t, name, with_state))
    disk_kill = [t for t in args.disk_full_kill.split(",") if t]
    for t in disk_kill:
        if t not in STACK:
            raise ValueError("--disk-full-kill: unknown process %r (one of %s)" % (t, ",".join(STACK)))
    at = args.disk_full_at_task if args.disk_full_at_task >= 0 else args.tasks // 2
    return {"net": net, "phases": [parse_phase(p) for p in args.net_phase],
            "kill_every_s": args.kill_every_s, "kill_targets": kill_targets, "kill_at": sorted(kill_at),
            "pause_every_s": args.pause_every_s, "pause_s": args.pause_s, "pause_targets": pause_targets,
            "disk_mb": args.disk_mb, "disk_full_at_task": at if args.disk_mb > 0 else -1,
            "disk_full_s": args.disk_full_s, "start_s": args.chaos_start_s, "seed": args.seed,
            "disk_full_kill": disk_kill,
            "netem": netem}


class StateDisk:
    """A small tmpfs for the stack's state (snapshots, executor state, LLM cache, recording),
    mounted by `run` before the stack starts (mounts are not per network namespace)."""

    def __init__(self, path, size_bytes):
        self.path = path
        self.size = int(size_bytes)

    def mount(self):
        self.unmount()  # a previous run's, if it was interrupted
        os.makedirs(self.path, exist_ok=True)
        subprocess.run(["mount", "-t", "tmpfs", "-o", "size=%d,mode=0755" % self.size, "coco_chaos_disk",
                        self.path], check=True)
        log("state disk: tmpfs of %.0f MB at %s" % (self.size / 2**20, self.path))

    def unmount(self):
        if os.path.ismount(self.path):
            subprocess.run(["umount", "-l", self.path], check=False)


# ---------------------------------------------------------------------------------------
# checks of the files the stack keeps


def _cbor_item(b, i, depth=0):
    """Parses one CBOR item at b[i] (the subset nlohmann::json::to_cbor writes); returns
    (value, next index). Raises ValueError on truncation or an unknown form."""
    if depth > 200 or i >= len(b):
        raise ValueError("truncated at byte %d" % i)
    ib = b[i]
    major, info = ib >> 5, ib & 31
    i += 1
    if major == 7:
        if info in (20, 21):
            return info == 21, i
        if info in (22, 23):
            return None, i
        n = {25: 2, 26: 4, 27: 8}.get(info)
        if n is None or i + n > len(b):
            raise ValueError("bad or truncated simple/float at byte %d" % (i - 1))
        import struct
        fmt = {2: ">e", 4: ">f", 8: ">d"}[n]
        return struct.unpack_from(fmt, b, i)[0], i + n
    if info < 24:
        arg = info
    elif info in (24, 25, 26, 27):
        n = 1 << (info - 24)
        if i + n > len(b):
            raise ValueError("truncated length at byte %d" % i)
        arg = int.from_bytes(b[i:i + n], "big")
        i += n
    else:
        raise ValueError("indefinite or reserved length at byte %d" % (i - 1))
    if major == 0:
        return arg, i
    if major == 1:
        return -1 - arg, i
    if major in (2, 3):
        if i + arg > len(b):
            raise ValueError("truncated string at byte %d" % i)
        s = bytes(b[i:i + arg])
        return (s.decode("utf-8", "replace") if major == 3 else s), i + arg
    if major == 4:
        out = []
        for _ in range(arg):
            v, i = _cbor_item(b, i, depth + 1)
            out.append(v)
        return out, i
    if major == 5:
        out = {}
        for _ in range(arg):
            k, i = _cbor_item(b, i, depth + 1)
            v, i = _cbor_item(b, i, depth + 1)
            out[k if not isinstance(k, list) else str(k)] = v
        return out, i
    raise ValueError("CBOR tag at byte %d (not written by the estimator)" % (i - 1))


def check_estimator_snapshot(path):
    """"" if the file is a whole version-2 estimator snapshot, else what is wrong."""
    try:
        with open(path, "rb") as f:
            b = f.read()
    except FileNotFoundError:
        return ""
    try:
        v, n = _cbor_item(b, 0)
    except ValueError as e:
        return "%s: not whole CBOR (%d bytes): %s" % (path, len(b), e)
    if n != len(b):
        return "%s: %d bytes after the CBOR item" % (path, len(b) - n)
    if not isinstance(v, dict) or v.get("format") != "coco_estimator_snapshot" or v.get("version") != 2:
        return "%s: not a version-2 coco_estimator_snapshot" % path
    return ""


def check_executor_state(path):
    try:
        with open(path) as f:
            json.load(f)
    except FileNotFoundError:
        return ""
    except (ValueError, UnicodeDecodeError) as e:
        return "%s: not whole JSON: %s" % (path, e)
    return ""


def leftover_tmp(disk):
    return sorted(f for f in os.listdir(disk) if ".tmp." in f)


# ---------------------------------------------------------------------------------------
# the injector (inside the namespace)


def _pgroup_members(pgid):
    out = []
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % d) as f:
                st = f.read()
            if int(st[st.rfind(")") + 2:].split()[2]) == pgid:
                out.append((int(d), st[st.find("(") + 1:st.rfind(")")]))
        except (OSError, ValueError, IndexError):
            continue
    return sorted(out)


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


# ---------------------------------------------------------------------------------------
# what must hold, from the supervisor's log and the task rows (after the run)

_LINE = re.compile(r"^(\S+)\s*\| (.*)$")
_PUBLISHED = re.compile(r"belief seq=(\d+) of episode '([^']*)' saved and published")
_RESTORED = re.compile(r"restored belief seq=(\d+) of episode '([^']*)'")
_COMMAND = re.compile(r"\] command (\d+): (.*)$")
_EP_RESTORED = re.compile(r"next command id (\d+)")


def check_log(path):
    """Acknowledged state across restarts, from the nodes' own lines in the supervisor's log:
      estimator  every instance's first belief of an episode is never older (seq) than the
                 last one the previous instance published of it;
      executor   a command id is never sent for two different actions (a restart from an
                 older state would reuse ids), and a restored next id is above every id sent.
    Returns a dict of counts and the list of findings (each names the lines)."""
    est_prev = None          # (episode, seq) last published by the previous estimator instance
    est_last = None
    est_first_checked = True
    ex_prev_max = 0          # highest command id sent by previous executor instances
    ex_cmds = {}             # command id -> the action it was first sent for
    ex_max = 0
    ex_started = False
    res = {"estimator_restarts": 0, "belief_restored": 0, "executor_restarts": 0, "episode_restored": 0,
           "gave_up": 0, "watchdog": 0, "write_failures": {}, "findings": [], "lost": []}
    try:
        f = open(path, errors="replace")
    except FileNotFoundError:
        res["findings"].append("no log %s" % path)
        return res
    with f:
        for n, line in enumerate(f, 1):
            m = _LINE.match(line.rstrip("\n"))
            if not m:
                continue
            who, text = m.group(1), m.group(2)
            if who == "coco-launch":
                if "gave up after" in text:
                    res["gave_up"] += 1
                    res["findings"].append("line %d: %s" % (n, text))
                if "no heartbeat for" in text:
                    res["watchdog"] += 1
                continue
            if re.search(r"No space left|ENOSPC|disk is full|database or disk is full", text):
                res["write_failures"][who] = res["write_failures"].get(who, 0) + 1
            if who == "estimator":
                if "] coco_estimator: method " in text:  # a new instance
                    if est_last is not None or est_prev is not None:
                        res["estimator_restarts"] += 1
                    est_prev = est_last if est_last is not None else est_prev
                    est_last = None
                    est_first_checked = False
                    continue
                r = _RESTORED.search(text)
                if r:
                    res["belief_restored"] += 1
                p = _PUBLISHED.search(text)
                if p:
                    seq, ep = int(p.group(1)), p.group(2)
                    if not est_first_checked and est_prev is not None:
                        est_first_checked = True
                        if ep == est_prev[0] and seq < est_prev[1]:
                            res["lost"].append(
                                "line %d: estimator restarted with belief seq=%d of '%s', older than the "
                                "seq=%d published before the restart" % (n, seq, ep, est_prev[1]))
                    est_last = (ep, seq)
            elif who == "executor":
                if "] ready on " in text:
                    if ex_started:
                        res["executor_restarts"] += 1
                    ex_started = True
                    ex_prev_max = max(ex_prev_max, ex_max)
                    continue
                r = _EP_RESTORED.search(text)
                if r and ("restored episode" in text or "had finished" in text):
                    res["episode_restored"] += 1
                    if int(r.group(1)) <= ex_prev_max:
                        res["lost"].append(
                            "line %d: executor restored next command id %s, but command %d was already sent"
                            % (n, r.group(1), ex_prev_max))
                c = _COMMAND.search(text)
                if c:
                    cid, what = int(c.group(1)), c.group(2).strip()
                    # The same id for the same action is a re-send (a restored in-flight
                    # command); for another action it is a reused id.
                    if cid in ex_cmds and ex_cmds[cid] != what:
                        res["lost"].append(
                            "line %d: executor sent command id %d for '%s'; it was '%s' before"
                            % (n, cid, what, ex_cmds[cid]))
                    ex_cmds.setdefault(cid, what)
                    ex_max = max(ex_max, cid)
    return res


def _pct(values, q):
    if not values:
        return float("nan")
    v = sorted(values)
    return v[min(len(v) - 1, int(round(q * (len(v) - 1))))]


def summarize(chaos, rows, status, launch_log, rss_growth, fd_growth, thread_growth=0):
    """The chaos summary line and the lines that explain it."""
    res = check_log(launch_log)
    faults = list(chaos.rows)
    n = len(rows)
    ok = sum(r["success"] for r in rows)
    hangs = sum(1 for r in rows if r["exit"] == -9)
    procs = (status or {}).get("processes", [])
    restarts = sum(p["restarts"] for p in procs if p["name"] != "soak")
    # The status file says who is given up on now; the log every give-up (the same ones, or
    # more if the status is gone).
    gave_up = max(sum(1 for p in procs if p.get("gave_up")), res["gave_up"])
    dropped = passed = 0
    for _, d, p in chaos.loss_by_phase:
        dropped, passed = d, p  # cumulative
    loss_pct = 100.0 * dropped / max(1, dropped + passed)
    lost = len(chaos.state_problems) + len(res["lost"])
    walls = [r["wall_s"] for r in rows]
    line = ("chaos: tasks=%d success=%d kills=%d restarts=%d loss_pct=%.1f snapshots_lost=%d p99_task_s=%.1f"
            " hangs=%d pauses=%d gave_up=%d rss_growth_pct=%.1f fd_growth=%d thread_growth=%d"
            % (n, ok, chaos.kills, restarts, loss_pct, lost, _pct(walls, 0.99), hangs, chaos.pauses, gave_up,
               rss_growth, fd_growth, thread_growth))
    extra = []
    # Task times by what happened during the task.
    def during(r, kinds):
        return any(r["start_us"] <= f["wall_us"] <= r["end_us"] and f["kind"] in kinds for f in faults)
    disk = [f for f in faults if f["kind"] in ("disk_full", "disk_free")]
    def in_disk(r):
        if len(disk) < 2:
            return False
        return r["start_us"] <= disk[1]["wall_us"] and r["end_us"] >= disk[0]["wall_us"]
    groups = [("killed during", lambda r: during(r, ("kill",))),
              ("paused during", lambda r: during(r, ("pause",))),
              ("disk full during", in_disk),
              ("untouched", lambda r: not during(r, ("kill", "pause")) and not in_disk(r))]
    for label, pred in groups:
        sel = [r for r in rows if pred(r)]
        if sel:
            w = [r["wall_s"] for r in sel]
            extra.append("tasks %s: %d, %d succeeded, wall p50 %.1f s, p99 %.1f s, max %.1f s" % (
                label, len(sel), sum(r["success"] for r in sel), _pct(w, 0.5), _pct(w, 0.99), max(w)))
    # Network phases: the loss measured in each and the task times of tasks started in it.
    prev_d = prev_p = 0
    for label, d, p in chaos.loss_by_phase:
        extra.append("network %s: %d of %d packets dropped (%.2f %%)" % (
            label, d - prev_d, (d - prev_d) + (p - prev_p), 100.0 * (d - prev_d) / max(1, d - prev_d + p - prev_p)))
        prev_d, prev_p = d, p
    nets = [f for f in faults if f["kind"] == "net"]
    for i, f in enumerate(nets):
        end = nets[i + 1]["wall_us"] if i + 1 < len(nets) else float("inf")
        sel = [r["wall_s"] for r in rows if f["wall_us"] <= r["start_us"] < end]
        if sel:
            extra.append("tasks started under [%s]: %d, wall p50 %.1f s, p99 %.1f s" % (
                f["detail"], len(sel), _pct(sel, 0.5), _pct(sel, 0.99)))
    extra.append("netem: %s" % chaos.netem_line)
    by_target = {}
    for f in faults:
        if f["kind"] == "kill":
            by_target[f["target"]] = by_target.get(f["target"], 0) + 1
    extra.append("kills by process: %s" % (", ".join("%s %d" % kv for kv in sorted(by_target.items())) or "none"))
    extra.append("restarts by process: %s" % ", ".join("%s %d" % (p["name"], p["restarts"]) for p in procs
                                                      if p["name"] != "soak"))
    extra.append("restored: estimator %d restart(s), %d belief(s) restored; executor %d restart(s), %d episode "
                 "state(s) restored; supervisor watchdog kills %d" % (
                     res["estimator_restarts"], res["belief_restored"], res["executor_restarts"],
                     res["episode_restored"], res["watchdog"]))
    extra.append("disk-full errors reported by: %s" % (
        ", ".join("%s %d line(s)" % kv for kv in sorted(res["write_failures"].items())) or "nobody"))
    for p in chaos.state_problems:
        extra.append("state file problem: %s" % p)
    for f in res["lost"]:
        extra.append("acknowledged state lost: %s" % f)
    for f in res["findings"]:
        extra.append("finding: %s" % f)
    failed = [r for r in rows if not r["success"]]
    for r in failed[:20]:
        extra.append("failed task %d (%s, exit %s, %.0f s)" % (r["task"], r["target"], r["exit"], r["wall_s"]))
    # What must hold whatever the success count: no hang, nothing acknowledged lost, no give-up.
    held = hangs == 0 and lost == 0 and gave_up == 0
    return line, extra, held


# ---------------------------------------------------------------------------------------
# report: the figures docs/reliability.md quotes, from a run's committed CSVs


def report(d, baseline_task=20):
    """Lines of figures from DIR/tasks.csv, faults.csv and samples.csv (gzip accepted)."""
    import gzip

    def rows(name):
        for p, opener in ((os.path.join(d, name), open), (os.path.join(d, name + ".gz"), gzip.open)):
            if os.path.exists(p):
                with opener(p, "rt") as f:
                    return list(csv.DictReader(f))
        return []

    tasks, faults, samples = rows("tasks.csv"), rows("faults.csv"), rows("samples.csv")
    out = []
    walls = [float(r["wall_s"]) for r in tasks]
    ok = sum(r["success"] == "1" for r in tasks)
    hangs = sum(r["exit"] == "-9" for r in tasks)
    out.append("tasks %d, succeeded %d, hung %d; wall p50 %.1f s, p99 %.1f s, max %.1f s" % (
        len(tasks), ok, hangs, _pct(walls, 0.5), _pct(walls, 0.99), max(walls or [0])))
    kinds = {}
    for f in faults:
        kinds[f["kind"]] = kinds.get(f["kind"], 0) + 1
    out.append("faults: " + ", ".join("%s %d" % kv for kv in sorted(kinds.items())))
    per = {}
    for f in faults:
        if f["kind"] == "kill":
            per[f["target"]] = per.get(f["target"], 0) + 1
    out.append("kills by process: " + ", ".join("%s %d" % kv for kv in sorted(per.items())))
    if tasks:
        span = (int(tasks[-1]["end_us"]) - int(tasks[0]["start_us"])) / 1e6
        out.append("run %.0f s (%.1f h); a kill every %.0f s on average" % (
            span, span / 3600, span / max(1, kinds.get("kill", 0))))
    windows = []
    for f in faults:
        if f["kind"] in ("disk_full", "pause"):
            end_kind = "disk_free" if f["kind"] == "disk_full" else "resume"
            end = next((g for g in faults if g["kind"] == end_kind and int(g["wall_us"]) >= int(f["wall_us"])
                        and (end_kind == "disk_free" or g["target"] == f["target"])), None)
            if end:
                windows.append((f["kind"], int(f["wall_us"]), int(end["wall_us"])))

    def touched(r, kind):
        a, b = int(r["start_us"]), int(r["end_us"])
        if kind == "kill":
            return any(f["kind"] == "kill" and a <= int(f["wall_us"]) <= b for f in faults)
        return any(k == kind and a <= w1 and b >= w0 for k, w0, w1 in windows)
    for kind, label in (("kill", "a SIGKILL during the task"), ("pause", "a pause during the task"),
                        ("disk_full", "the disk full during the task")):
        sel = [float(r["wall_s"]) for r in tasks if touched(r, kind)]
        if sel:
            out.append("tasks with %s: %d, wall p50 %.1f s, p99 %.1f s, max %.1f s" % (
                label, len(sel), _pct(sel, 0.5), _pct(sel, 0.99), max(sel)))
    clean = [float(r["wall_s"]) for r in tasks if not any(touched(r, k) for k in ("kill", "pause", "disk_full"))]
    if clean:
        out.append("tasks with none of them: %d, wall p50 %.1f s, p99 %.1f s, max %.1f s" % (
            len(clean), _pct(clean, 0.5), _pct(clean, 0.99), max(clean)))
    nets = [f for f in faults if f["kind"] == "net"]
    for i, f in enumerate(nets):
        end = int(nets[i + 1]["wall_us"]) if i + 1 < len(nets) else 1 << 62
        sel = [float(r["wall_s"]) for r in tasks if int(f["wall_us"]) <= int(r["start_us"]) < end]
        if sel:
            out.append("tasks started under [%s]: %d, wall p50 %.1f s, p99 %.1f s, max %.1f s" % (
                f["detail"], len(sel), _pct(sel, 0.5), _pct(sel, 0.99), max(sel)))
    # Memory, fds, threads from the sample after task `baseline_task` to the last, per process.
    n = len(tasks)
    base_n = min(baseline_task, max(1, n // 2))
    by = {}
    for s in samples:
        by.setdefault(s["process"], []).append(s)
    worst = {"rss": -1e9, "fds": -1e9, "threads": -1e9}
    for name, ss in sorted(by.items()):
        base = next((s for s in ss if int(s["tasks_done"]) >= base_n and s["why"] == "task"), None)
        if not base:
            continue
        last = ss[-1]
        g = 100.0 * (int(last["rss_kb"]) - int(base["rss_kb"])) / max(1, int(base["rss_kb"]))
        mx = max(int(s["rss_kb"]) for s in ss if int(s["tasks_done"]) >= base_n)
        out.append("%s: rss %d -> %d kB (%+.1f %%, max %d), fds %s -> %s, threads %s -> %s, restarts %s" % (
            name, int(base["rss_kb"]), int(last["rss_kb"]), g, mx, base["fds"], last["fds"], base["threads"],
            last["threads"], max(int(s["restarts"]) for s in ss)))
        if name != "logger":
            worst["rss"] = max(worst["rss"], g)
            worst["fds"] = max(worst["fds"], int(last["fds"]) - int(base["fds"]))
            worst["threads"] = max(worst["threads"], int(last["threads"]) - int(base["threads"]))
    out.append("stack (not the recorder) from task %d: rss growth max %+.1f %%, fd growth max %d, thread growth max %d"
               % (base_n, worst["rss"], worst["fds"], worst["threads"]))
    return out


if __name__ == "__main__":
    import argparse
    ap = argparse.ArgumentParser(description="figures of a chaos soak run from its CSVs")
    ap.add_argument("cmd", choices=["report"])
    ap.add_argument("dir")
    ap.add_argument("--baseline-task", type=int, default=20)
    a = ap.parse_args()
    for line in report(a.dir, a.baseline_task):
        print(line)
