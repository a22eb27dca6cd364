"""StoppingMixin, a part of Supervisor (supervisor.py): stopping the set, in reverse start
order, the stop signal then SIGKILL after grace_s, and the orphans left behind."""

import os
import signal
import time

from .osutil import _group_alive, _signal_group


class StoppingMixin:
    """The Supervisor's stopping of the set."""

    # ----- stopping ------------------------------------------------------------------------
    def _begin_stop(self, code: int):
        if self.phase == "stopping":
            return
        self.phase = "stopping"
        if self.exit_code is None:
            self.exit_code = code
        for c in self.children:
            if c.state in ("waiting", "backoff"):
                c.state = "stopped" if c.state == "backoff" else "waiting"
        self.stop_queue = [c for c in reversed(self.children) if c.pgid is not None]
        if self.monitor is not None:
            self.stop_queue.append(self.monitor)
        alive = [c.spec.name for c in self.stop_queue if c.pid is not None and c is not self.monitor]
        if alive:
            self.out.say("stopping " + ", ".join(alive))
        self.dirty = True

    def _advance_stop(self):
        now = time.monotonic()
        while self.stop_queue:
            c = self.stop_queue[0]
            if c.pid is None and (c.pgid is None or not _group_alive(c.pgid)):
                c.pgid = None
                if c.state not in ("exited", "failed"):
                    c.state = "stopped"
                self.stop_queue.pop(0)
                self.dirty = True
                continue
            if c.kill_at is None:
                if c.pid is not None:
                    c.state = "stopping"
                self._terminate(c)
            elif not c.killed and now >= c.kill_at:
                self.out.say(f"{c.spec.name} still running {c.spec.grace_s:g} s after"
                             f" {signal.Signals(c.spec.stop_signal).name}: SIGKILL")
                _signal_group(c.pgid, signal.SIGKILL)
                c.killed = True
            elif c.killed and now >= c.kill_at + 10.0:
                self.out.say(f"{c.spec.name}: process group {c.pgid} survives SIGKILL; leaving it")
                c.pgid = None
                continue
            return

    def _kill_all(self):
        for c in self._all():
            if c.pgid is not None:
                _signal_group(c.pgid, signal.SIGKILL)
                c.killed = True
                c.kill_at = c.kill_at or time.monotonic()

    def _kill_orphans(self):
        """SIGKILLs processes re-parented to us that left their group (setsid daemons)."""
        me = str(os.getpid())
        for d in os.listdir("/proc"):
            if not d.isdigit():
                continue
            try:
                with open(f"/proc/{d}/status", encoding="ascii", errors="replace") as f:
                    ppid = next((ln.split()[1] for ln in f if ln.startswith("PPid:")), None)
            except OSError:
                continue
            if ppid == me:
                try:
                    os.kill(int(d), signal.SIGKILL)
                    os.waitpid(int(d), 0)
                except (OSError, ChildProcessError):
                    pass
