"""Child: one supervised process (or the heartbeat monitor) and its run history, as the
supervisor (supervisor.py) keeps it."""

import subprocess
from typing import Dict, List, Optional

from . import config as cfg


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
