"""The supervisor: one single-threaded event loop over child pipes, signals and timers.

Children run in their own session (so a terminal's Ctrl-C reaches only the supervisor, and
one killpg stops a child with all its grandchildren) and get SIGKILL if the supervisor dies
(PR_SET_PDEATHSIG). The supervisor is a child subreaper, so orphaned grandchildren are
re-parented to it and reaped here, and a process group is empty exactly when killpg(pgid, 0)
fails.

The Supervisor class is split by concern: this file has its setup, the processes (start,
exit, restart policy), their output and the loop; heartbeat.py the heartbeat monitor and
the watchdog, stopping.py the stopping of the set, status_report.py the status (mixins of
Supervisor). osutil.py has the OS calls, child.py Child, printer.py Printer.
"""

import errno
import os
import selectors
import shutil
import signal
import subprocess
import sys
import time
from typing import Dict, List, Optional

from . import config as cfg
from . import status as st
from .child import Child
from .heartbeat import HeartbeatMixin
# cli.py imports in_isolated_netns from here.
from .osutil import (PR_SET_CHILD_SUBREAPER, _child_setup, _describe_exit, _prctl,  # noqa: F401
                     _signal_group, in_isolated_netns, netns_id)
from .printer import SUPERVISOR, Printer
from .status_report import STATUS_FILE_PERIOD_S, StatusMixin  # noqa: F401
from .stopping import StoppingMixin

# Exit codes of coco-launch besides a oneshot's own code.
EXIT_OK = 0
EXIT_SOME_FAILED = 1       # every process ended by itself and at least one failed
EXIT_BAD_LAUNCH = 2        # bad flags or launch file
EXIT_REQUIRED_GAVE_UP = 3  # a `required: true` process gave up
LOOP_PERIOD_S = 0.1        # [s] select timeout; all timers are checked at this resolution
MONITOR_BACKOFF_S = (1.0, 30.0)  # [s] heartbeat monitor restart delay, initial and max


class Supervisor(HeartbeatMixin, StoppingMixin, StatusMixin):
    def __init__(self, spec: cfg.LaunchSpec, status_file: str, status_period: float,
                 isolated: bool):
        self.spec = spec
        self.status_file = status_file
        self.status_period = status_period
        self.isolated = isolated
        self.children = [Child(p) for p in spec.processes]
        self.out = Printer([c.spec.name for c in self.children])
        self.sel = selectors.DefaultSelector()
        self.phase = "starting"   # starting | running | stopping | stopped
        self.exit_code: Optional[int] = None
        self.stop_queue: List[Child] = []
        self.pending_signals: List[int] = []
        self.t0 = time.monotonic()
        # This run of the set: what a restarted child may resume from (coco_sim's scenario).
        self.launch_id = f"{os.getpid()}-{int(time.time() * 1e6)}"
        self.dirty = True
        self.last_status_write = 0.0
        self.last_status_print = time.monotonic()
        self.monitor: Optional[Child] = None
        self.monitor_state = "off"   # off | unavailable | running | restarting
        self.monitor_delay = MONITOR_BACKOFF_S[0]
        self.monitor_next = 0.0
        self.monitor_since = 0.0  # [s] monotonic: the monitor's current run began

    # ----- setup ---------------------------------------------------------------------------
    def _install_signals(self):
        r, w = os.pipe()
        os.set_blocking(r, False)
        os.set_blocking(w, False)
        self.wake_r = r
        signal.set_wakeup_fd(w, warn_on_full_buffer=False)
        self.sel.register(r, selectors.EVENT_READ, None)
        for s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP, signal.SIGUSR1, signal.SIGCHLD):
            signal.signal(s, lambda signum, _frame: self.pending_signals.append(signum))

    def _child_env(self, spec: cfg.ProcessSpec) -> Dict[str, str]:
        env = dict(os.environ)
        env.setdefault("PYTHONUNBUFFERED", "1")  # Python children: no block-buffered pipes
        env["COCO_LAUNCH"] = self.spec.name
        env["COCO_LAUNCH_ID"] = self.launch_id
        env["COCO_LAUNCH_PROCESS"] = spec.name
        for k, v in spec.env.items():
            if v is None:
                env.pop(k, None)
            else:
                env[k] = v
        return env

    def _lcm_url(self) -> str:
        return self.spec.env.get("LCM_DEFAULT_URL") or os.environ.get("LCM_DEFAULT_URL") or ""

    # ----- processes -----------------------------------------------------------------------
    def _spawn(self, c: Child) -> bool:
        """Starts c; on failure to exec, records the error and returns False."""
        spec = c.spec
        env = self._child_env(spec)
        argv = list(spec.argv)
        if "/" not in argv[0]:
            found = shutil.which(argv[0], path=env.get("PATH"))
            if found:
                argv[0] = found
        try:
            p = subprocess.Popen(argv, stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, cwd=spec.cwd, env=env,
                                 start_new_session=True, preexec_fn=_child_setup)
        except OSError as e:
            code = 127 if e.errno in (errno.ENOENT, errno.ENOTDIR) else 126
            self.out.say(f"{spec.name}: error: cannot start {argv[0]!r} in {spec.cwd}: {e.strerror}")
            c.last_exit = {"code": code, "signal": None, "wall": time.time(),
                           "error": f"cannot start: {e.strerror}"}
            return False
        now = time.monotonic()
        c.popen, c.pid, c.pgid = p, p.pid, p.pid
        c.started_at, c.start_wall = now, time.time()
        c.starts += 1
        c.pids.append(p.pid)
        c.killed, c.kill_at, c.ready_failed, c.ready_at = False, None, False, None
        c.watchdog_fired = False
        for stream in (p.stdout, p.stderr):
            fd = stream.fileno()
            os.set_blocking(fd, False)
            c.bufs[fd] = bytearray()
            c.files[fd] = stream
            c.is_err[fd] = stream is p.stderr
            self.sel.register(fd, selectors.EVENT_READ, c)
        self.dirty = True
        return True

    def _start(self, c: Child, restart: bool):
        if restart:
            c.restarts += 1
        c.state = "starting"
        what = f"restart {c.restarts}" if restart else "start"
        c.started_at = time.monotonic()
        if not self._spawn(c):
            self._after_exit(c, c.last_exit["code"])
            return
        self.out.say(f"{what} {c.spec.name} pid {c.pid}: {' '.join(c.spec.argv)}"
                     + (f" (ready: {c.spec.ready.describe()})" if c.spec.ready.kind != "none"
                        else ""))
        if c.spec.ready.kind == "none":
            self._set_ready(c, "started")
        elif c.spec.ready.kind == "heartbeat" and self.monitor_state not in ("running",
                                                                             "restarting"):
            self._set_ready(c, "heartbeat monitor off, not waiting")

    def _set_ready(self, c: Child, why: str):
        c.state = "running"
        c.settled = True
        c.ready_at = time.monotonic()
        if c.spec.ready.kind == "after":
            self.out.say(f"{c.spec.name} ready after {c.ready_at - c.started_at:.1f} s")
        elif c.spec.ready.kind != "none":
            self.out.say(f"{c.spec.name} ready ({why}) after {c.ready_at - c.started_at:.1f} s")
        self.dirty = True

    def _terminate(self, c: Child, sig: Optional[int] = None):
        """Sends the stop signal to c's group; SIGKILL follows after grace_s."""
        if c.pgid is None:
            return
        _signal_group(c.pgid, sig or c.spec.stop_signal)
        if c.kill_at is None:
            c.kill_at = time.monotonic() + c.spec.grace_s

    def _reap(self):
        while True:
            try:
                pid, status = os.waitpid(-1, os.WNOHANG)
            except ChildProcessError:
                return
            if pid == 0:
                return
            code = os.waitstatus_to_exitcode(status)
            owner = next((c for c in self._all() if c.pid == pid), None)
            if owner is None:
                continue  # an orphaned grandchild re-parented to us: reaped, nothing else
            if owner.popen is not None:
                owner.popen.returncode = code  # keeps Popen from waiting on a reaped pid
            self._on_exit(owner, code)

    def _all(self) -> List[Child]:
        return self.children + ([self.monitor] if self.monitor else [])

    def _drain(self, c: Child):
        """Reads what is left in c's pipes (the leader has exited) and closes them."""
        for fd in list(c.bufs):
            self._read(c, fd, final=True)

    def _on_exit(self, c: Child, code: int):
        now = time.monotonic()
        ran = now - c.started_at
        c.pid = None
        self._drain(c)
        c.last_exit = {"code": code if code >= 0 else None,
                       "signal": signal.Signals(-code).name if code < 0 else None,
                       "wall": time.time(), "ran_s": round(ran, 3)}
        self.dirty = True
        if c is self.monitor:
            if self.phase != "stopping":
                self.monitor_state = "restarting"
                self.monitor_next = now + self.monitor_delay
                self.out.say(f"heartbeat monitor exited ({_describe_exit(code)}): restarting"
                             f" in {self.monitor_delay:g} s")
                self.monitor_delay = min(self.monitor_delay * 2, MONITOR_BACKOFF_S[1])
            return
        if self.phase == "stopping" or c.state == "stopping":
            c.state = "stopped"
            self.out.say(f"{c.spec.name} stopped ({_describe_exit(code)})")
            return
        # Whatever the leader left in its group goes with it.
        if c.pgid is not None:
            _signal_group(c.pgid, signal.SIGKILL)
        how = _describe_exit(code)
        if c.ready_failed:
            how += ", not ready in time"
        if c.watchdog_fired:
            how += ", by the heartbeat watchdog"
        self.out.say(f"{c.spec.name} exited ({how}) after {ran:.1f} s")
        self._after_exit(c, code)

    def _after_exit(self, c: Child, code: int):
        now = time.monotonic()
        spec = c.spec
        failed = code != 0 or c.ready_failed
        if spec.oneshot:
            c.state = "exited" if not failed else "failed"
            c.settled = True
            rc = code if code >= 0 else 128 - code
            self.out.say(f"oneshot {spec.name} finished with {_describe_exit(code)}: stopping"
                         f" the set, exit code {rc}")
            self._begin_stop(rc)
            return
        again = spec.restart == "always" or (spec.restart == "on-failure" and failed)
        # A run of backoff.reset_after_s proves the process can start: only restarts in a row
        # without one count towards max_restarts (a process killed now and then over a long
        # day is restarted every time; one that cannot start is given up on).
        if again and now - c.started_at >= spec.backoff.reset_after_s and not c.ready_failed:
            c.consecutive = 0
        if again and 0 <= spec.max_restarts <= c.consecutive:
            c.state, c.gave_up, c.settled = "failed", True, True
            self.out.say(f"{spec.name}: gave up after {c.consecutive} restart(s) in a row that ran"
                         f" less than {spec.backoff.reset_after_s:g} s (max_restarts"
                         f" {spec.max_restarts}; {c.restarts} in all; last {_describe_exit(code)})")
            if spec.required:
                self.out.say(f"required process {spec.name} gave up: stopping the set")
                self._begin_stop(EXIT_REQUIRED_GAVE_UP)
            return
        if again:
            delay = min(spec.backoff.max_s, spec.backoff.initial_s * (2 ** c.consecutive))
            c.consecutive += 1
            c.state, c.next_start_at = "backoff", now + delay
            limit = "unlimited" if spec.max_restarts < 0 else f"{c.consecutive} of {spec.max_restarts} in a row"
            self.out.say(f"restarting {spec.name} in {delay:g} s (restart {c.restarts + 1};"
                         f" {limit})")
            return
        c.state = "failed" if failed else "exited"
        c.settled = True
        if failed and spec.required:
            c.gave_up = True
            self.out.say(f"required process {spec.name} failed (restart: {spec.restart}):"
                         " stopping the set")
            self._begin_stop(EXIT_REQUIRED_GAVE_UP)

    # ----- output --------------------------------------------------------------------------
    def _read(self, c: Child, fd: int, final: bool = False):
        buf = c.bufs.get(fd)
        if buf is None:
            return
        is_err = c.is_err[fd]
        eof = False
        while True:
            try:
                chunk = os.read(fd, 65536)
            except BlockingIOError:
                break
            except OSError:
                chunk = b""
            if not chunk:
                eof = True
                break
            buf += chunk
            if not final:
                break
        while True:
            nl = buf.find(b"\n")
            if nl < 0:
                if len(buf) > 65536:  # an endless line: pass it on in pieces
                    nl = len(buf)
                else:
                    break
            line = bytes(buf[:nl]).decode("utf-8", "replace").rstrip("\r")
            del buf[:nl + 1]
            self._line(c, line, is_err)
        if eof or final:
            if buf:
                self._line(c, bytes(buf).decode("utf-8", "replace"), is_err)
                buf.clear()
            if eof:
                self.sel.unregister(fd)
                c.files.pop(fd).close()
                del c.bufs[fd], c.is_err[fd]

    def _line(self, c: Child, line: str, is_err: bool):
        if c is self.monitor:
            hb = st.parse_heartbeat(line)
            if hb:
                self._on_heartbeat(*hb)
            elif is_err and "] [info]" not in line:
                self.out.line(SUPERVISOR, f"heartbeat monitor: {line}", sys.stderr)
            return
        self.out.line(c.spec.name, line, sys.stderr if is_err else sys.stdout)
        if (c.state == "starting" and c.spec.ready.kind == "log"
                and c.spec.ready.log.search(line)):
            self._set_ready(c, f"log /{c.spec.ready.log.pattern}/")

    # ----- the loop ------------------------------------------------------------------------
    def _handle_signals(self):
        try:
            while os.read(self.wake_r, 4096):
                pass
        except BlockingIOError:
            pass
        sigs, self.pending_signals = self.pending_signals, []
        for s in sigs:
            if s == signal.SIGUSR1:
                self.print_status()
            elif s in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
                if self.phase == "stopping":
                    self.out.say(f"{signal.Signals(s).name} again: SIGKILL to everything")
                    self._kill_all()
                else:
                    self.out.say(f"{signal.Signals(s).name}: stopping the set")
                    self._begin_stop(EXIT_OK)

    def _advance_start(self):
        """Starts the next processes in list order once the previous one is ready."""
        for i, c in enumerate(self.children):
            if c.state != "waiting":
                continue
            if i > 0 and not self.children[i - 1].settled:
                return
            self._start(c, restart=False)
            if self.phase == "stopping":
                return
        if self.phase == "starting" and all(c.settled for c in self.children):
            self.phase = "running"
            self.dirty = True

    def _timers(self):
        now = time.monotonic()
        for c in self.children:
            if c.state == "backoff" and now >= c.next_start_at:
                self._start(c, restart=True)
                if self.phase == "stopping":
                    return
            elif c.state == "starting" and c.pid is not None:
                r = c.spec.ready
                if r.kind == "after" and now - c.started_at >= r.after_s:
                    self._set_ready(c, f"after {r.after_s:g} s")
                elif not c.ready_failed and now - c.started_at >= r.timeout_s:
                    self.out.say(f"{c.spec.name} not ready after {r.timeout_s:g} s"
                                 f" (ready: {r.describe()}): stopping it")
                    c.ready_failed = True
                    self._terminate(c)
            self._watchdog(c, now)
            if c.kill_at is not None and not c.killed and now >= c.kill_at and c.pgid is not None \
                    and self.phase != "stopping":
                _signal_group(c.pgid, signal.SIGKILL)
                c.killed = True
        if self.monitor_state == "restarting" and now >= self.monitor_next:
            self._start_monitor()
        if not any(c.state in ("waiting", "starting", "running", "backoff")
                   for c in self.children):
            failed = any(c.state == "failed" for c in self.children)
            self.out.say("every process has ended" + (" (some failed)" if failed else ""))
            self._begin_stop(EXIT_SOME_FAILED if failed else EXIT_OK)

    def run(self) -> int:
        _prctl(PR_SET_CHILD_SUBREAPER, 1)
        self._install_signals()
        self.out.say(f"launch {self.spec.name} ({os.path.relpath(self.spec.path)}), pid"
                     f" {os.getpid()}, {'isolated netns' if self.isolated else 'host netns'},"
                     f" status file {self.status_file}")
        url = self._lcm_url()
        if not self.isolated and (not url or url.startswith("udpm")):
            self.out.say("WARNING: host network namespace: children using LCM udpm would send"
                         " multicast to the host network; use --isolated")
        self._setup_monitor()
        self._write_status(force=True)
        try:
            while True:
                self._handle_signals()
                self._reap()
                if self.phase in ("starting", "running"):
                    self._advance_start()
                if self.phase in ("starting", "running"):
                    self._timers()
                if self.phase == "stopping":
                    self._advance_stop()
                    if not self.stop_queue:
                        break
                now = time.monotonic()
                if self.status_period > 0 and now - self.last_status_print >= self.status_period:
                    self.last_status_print = now
                    self.print_status()
                self._write_status()
                for key, _ in self.sel.select(LOOP_PERIOD_S):
                    if key.data is not None:
                        self._read(key.data, key.fd)
        finally:
            self._kill_all()
            self._kill_orphans()
            self._reap()
        self.phase = "stopped"
        if self.monitor_state in ("running", "restarting"):
            self.monitor_state = "stopped"
        code = self.exit_code if self.exit_code is not None else EXIT_OK
        self.exit_code = code
        self._write_status(force=True)
        self.out.say(f"stopped {self.spec.name}, exit code {code}")
        return code
