"""HeartbeatMixin, a part of Supervisor (supervisor.py): the heartbeat monitor (a listener
whose lines say which process sent a heartbeat) and the watchdog, which SIGKILLs a running
process whose heartbeats stopped."""

import os
import shutil
import signal
import time

from . import config as cfg
from .child import Child
from .osutil import _pgid_of, _signal_group


class HeartbeatMixin:
    """The Supervisor's heartbeat monitor and watchdog."""

    def _setup_monitor(self):
        hb = self.spec.heartbeat
        url = self._lcm_url()
        if hb.monitor == "off":
            self.monitor_state = "off"
            return
        if hb.monitor == "auto" and not self.isolated and (not url or url.startswith("udpm")):
            self.monitor_state = "off"
            self.out.say("heartbeat monitor off: udpm on the host network is not allowed here"
                         " (use --isolated, or heartbeat: {monitor: true})")
            return
        prog = hb.argv[0]
        if not (os.path.isfile(prog) and os.access(prog, os.X_OK)) and not shutil.which(prog):
            self.monitor_state = "unavailable"
            self.out.say(f"heartbeat ages unavailable: {prog} not found (build coco_ping, or"
                         " set heartbeat.command)")
            return
        spec = cfg.ProcessSpec(name="(heartbeat)", argv=list(hb.argv), env=dict(self.spec.env),
                               cwd=self.spec.root, grace_s=1.0)
        self.monitor = Child(spec)
        self._start_monitor()

    def _start_monitor(self):
        if self._spawn(self.monitor):
            self.monitor_state = "running"
            self.monitor_since = time.monotonic()
        else:
            self.monitor_state = "unavailable"
            self.monitor = None

    def _on_heartbeat(self, name: str, pid: int, seq: int):
        now = time.monotonic()
        running = [c for c in self.children if c.pid is not None]
        owner = next((c for c in running if c.pid == pid), None)
        if owner is None:
            pg = _pgid_of(pid)
            owner = next((c for c in running if pg is not None and c.pgid == pg), None)
        if owner is None:
            owner = next((c for c in running if c.spec.heartbeat_name == name), None)
        if owner is None:
            return
        owner.hb_at, owner.hb_seq = now, seq
        if owner.state == "starting" and owner.spec.ready.kind == "heartbeat":
            self._set_ready(owner, f"heartbeat from {name} pid {pid}")

    def _watchdog(self, c: Child, now: float):
        """SIGKILLs a running process whose heartbeats stopped for heartbeat_timeout_s: hung,
        or paused (SIGSTOP). Only once the process has sent one since its start and the
        monitor has been up for the whole timeout (a monitor restart is not a hang)."""
        t = c.spec.heartbeat_timeout_s
        if (t <= 0 or c.state != "running" or c.pid is None or c.hb_at is None or c.kill_at is not None
                or c.hb_at < c.started_at or self.monitor_state != "running"):
            return
        if now - self.monitor_since < t:
            return
        silent = now - c.hb_at
        if silent > t:
            self.out.say(f"{c.spec.name}: no heartbeat for {silent:.1f} s (heartbeat_timeout_s {t:g}):"
                         f" hung or paused; SIGKILL pid {c.pid} and restart")
            c.watchdog_kills += 1
            c.watchdog_fired = True
            _signal_group(c.pgid, signal.SIGKILL)
            c.killed = True
            c.kill_at = now
