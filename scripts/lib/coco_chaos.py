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

The code is split by concern: this file has the options, `StateDisk` and the `report`
command line; coco_chaos_common.py what the modules share, coco_chaos_state.py the state
file checks, coco_chaos_inject.py `Chaos`, coco_chaos_check.py `check_log` and
`summarize`, coco_chaos_report.py `report`. Their names are imported here, so
`coco_chaos.Chaos` and the rest keep working.
"""
import os
import re
import subprocess

from coco_chaos_common import NET_KEYS, STACK, STATE_FILES, _pct, log  # noqa: F401
# The other concerns' modules (coco_soak uses coco_chaos.Chaos and coco_chaos.summarize).
from coco_chaos_check import check_log, summarize  # noqa: F401
from coco_chaos_inject import Chaos, _pgroup_members  # noqa: F401
from coco_chaos_report import report
from coco_chaos_state import (_cbor_item, check_estimator_snapshot, check_executor_state,  # noqa: F401
                              leftover_tmp)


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


if __name__ == "__main__":
    import argparse
    ap = argparse.ArgumentParser(description="figures of a chaos soak run from its CSVs")
    ap.add_argument("cmd", choices=["report"])
    ap.add_argument("dir")
    ap.add_argument("--baseline-task", type=int, default=20)
    a = ap.parse_args()
    for line in report(a.dir, a.baseline_task):
        print(line)
