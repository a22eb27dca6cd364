"""The supervisor: one single-threaded event loop over child pipes, signals and timers.

Children run in their own session (so a terminal's Ctrl-C reaches only the supervisor, and
one killpg stops a child with all its grandchildren) and get SIGKILL if the supervisor dies
(PR_SET_PDEATHSIG). The supervisor is a child subreaper, so orphaned grandchildren are
re-parented to it and reaped here, and a process group is empty exactly when killpg(pgid, 0)
fails.
"""

import ctypes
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

PR_SET_PDEATHSIG = 1
PR_SET_CHILD_SUBREAPER = 36
SUPERVISOR = "coco-launch"
# Exit codes of coco-launch besides a oneshot's own code.
EXIT_OK = 0
EXIT_SOME_FAILED = 1       # every process ended by itself and at least one failed
EXIT_BAD_LAUNCH = 2        # bad flags or launch file
EXIT_REQUIRED_GAVE_UP = 3  # a `required: true` process gave up
LOOP_PERIOD_S = 0.1        # [s] select timeout; all timers are checked at this resolution
STATUS_FILE_PERIOD_S = 1.0  # [s] status file refresh (heartbeat ages, uptimes)
MONITOR_BACKOFF_S = (1.0, 30.0)  # [s] heartbeat monitor restart delay, initial and max

_libc = ctypes.CDLL(None, use_errno=True)


def _prctl(option: int, arg: int) -> None:
    _libc.prctl(option, ctypes.c_ulong(arg), 0, 0, 0)


def _child_setup():
    # Runs in the child between fork and exec (single-threaded parent, so this is safe).
    _prctl(PR_SET_PDEATHSIG, signal.SIGKILL)


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
        return True
    except ProcessLookupError:
        return False
    except PermissionError:
        return True


def _signal_group(pgid: int, sig: int) -> None:
    try:
        os.killpg(pgid, sig)
    except (ProcessLookupError, PermissionError):
        pass


def _pgid_of(pid: int) -> Optional[int]:
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii", errors="replace") as f:
            return int(f.read().rsplit(")", 1)[1].split()[2])
    except (OSError, ValueError, IndexError):
        return None


def in_isolated_netns() -> bool:
    """True when this network namespace has no interface but lo (/proc/net is per netns)."""
    try:
        with open("/proc/net/dev", encoding="ascii") as f:
            names = [ln.split(":", 1)[0].strip() for ln in f.readlines()[2:]]
    except OSError:
        return False
    return names == ["lo"]


def netns_id() -> Optional[str]:
    try:
        return os.readlink("/proc/self/ns/net")
    except OSError:
        return None


def _describe_exit(code: int) -> str:
    if code < 0:
        try:
            return signal.Signals(-code).name
        except ValueError:
            return f"signal {-code}"
    return f"code {code}"


class Printer:
    """Writes `name | line` with the names aligned; coloured when stdout is a terminal."""
    COLOURS = (36, 33, 32, 35, 34, 91, 92, 93, 94, 95, 96)

    def __init__(self, names: List[str]):
        self.width = max(len(n) for n in names + [SUPERVISOR])
        self.colour = sys.stdout.isatty() and not os.environ.get("NO_COLOR")
        self.codes = {n: self.COLOURS[i % len(self.COLOURS)] for i, n in enumerate(names)}
        self.codes[SUPERVISOR] = 1
        self.broken = False

    def line(self, name: str, text: str, stream=None) -> None:
        if self.broken:
            return
        stream = stream or sys.stdout
        label = name.ljust(self.width)
        if self.colour:
            label = f"\033[{self.codes.get(name, 37)}m{label}\033[0m"
        try:
            stream.write(f"{label} | {text}\n")
            stream.flush()
        except BrokenPipeError:
            self.broken = True  # the reader went away; keep supervising silently

    def say(self, text: str) -> None:
        self.line(SUPERVISOR, text)


class Child:
    """One supervised process (or the heartbeat monitor) and its run history."""

    def __init__(self, spec: cfg.ProcessSpec):
        self.spec = spec
        self.state = "waiting"   # waiting|starting|running|backoff|exited|failed|stopping|stopped
        self.popen: Optional[subprocess.Popen] = None
        self.pid: Optional[int] = None      # current leader pid, None when not running
        self.pgid: Optional[int] = None     # group to signal; kept until the group is empty
        self.started_at = 0.0               # [s] monotonic
        self.start_wall = 0.0               # [s] epoch
        self.starts = 0
        self.restarts = 0
        self.consecutive = 0                # failures without a run of backoff.reset_after_s
        self.next_start_at = 0.0            # [s] monotonic, in state backoff
        self.settled = False                # ready or finished once: the next one may start
        self.ready_at: Optional[float] = None
        self.ready_failed = False           # stopped for missing its readiness deadline
        self.kill_at: Optional[float] = None  # [s] monotonic: SIGKILL the group then
        self.killed = False
        self.last_exit: Optional[dict] = None
        self.gave_up = False
        self.hb_at: Optional[float] = None  # [s] monotonic time of the last heartbeat
        self.hb_seq: Optional[int] = None
        self.pids: List[int] = []           # every pid this entry ever had
        self.watchdog_kills = 0             # SIGKILLs for a missed heartbeat_timeout_s
        self.watchdog_fired = False         # the current run was killed by the watchdog
        self.bufs: Dict[int, bytearray] = {}  # open pipe fd -> partial line
        self.files: Dict[int, object] = {}    # open pipe fd -> its file object (closes it)
        self.is_err: Dict[int, bool] = {}     # open pipe fd -> it is the child's stderr


class Supervisor:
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

    # ----- status --------------------------------------------------------------------------
    def status_doc(self) -> dict:
        now = time.monotonic()
        procs = []
        for c in self.children:
            procs.append({
                "name": c.spec.name, "state": c.state, "pid": c.pid, "pgid": c.pgid,
                "restarts": c.restarts, "starts": c.starts, "max_restarts": c.spec.max_restarts,
                "restart": c.spec.restart, "required": c.spec.required,
                "oneshot": c.spec.oneshot, "gave_up": c.gave_up,
                "ready": c.state == "running",
                "uptime_s": round(now - c.started_at, 3) if c.pid is not None else None,
                "last_exit": c.last_exit,
                "heartbeat_age_s": round(now - c.hb_at, 3) if c.hb_at is not None else None,
                "heartbeat_seq": c.hb_seq,
                "restarts_in_row": c.consecutive, "heartbeat_timeout_s": c.spec.heartbeat_timeout_s,
                "watchdog_kills": c.watchdog_kills,
                "pids": c.pids, "command": c.spec.argv,
            })
        return {
            "launch": self.spec.name, "file": os.path.abspath(self.spec.path),
            "state": self.phase, "exit_code": self.exit_code if self.phase == "stopped" else None,
            "supervisor_pid": os.getpid(), "isolated": self.isolated, "netns": netns_id(),
            "heartbeat_monitor": self.monitor_state,
            "heartbeat_monitor_pid": self.monitor.pid if self.monitor else None,
            "heartbeat_monitor_pids": self.monitor.pids if self.monitor else [],
            "uptime_s": round(now - self.t0, 3), "updated": time.time(),
            "processes": procs,
        }

    def _write_status(self, force=False):
        now = time.monotonic()
        if not force and not self.dirty and now - self.last_status_write < STATUS_FILE_PERIOD_S:
            return
        try:
            st.write_json_atomic(self.status_file, self.status_doc())
        except OSError as e:
            self.out.say(f"cannot write status file {self.status_file}: {e.strerror}")
        self.dirty = False
        self.last_status_write = now

    def print_status(self):
        for ln in st.format_table(self.status_doc()):
            self.out.say(ln)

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
