"""StatusMixin, a part of Supervisor (supervisor.py): the status document of the set,
written to the status file and printed as the table (status.py formats both)."""

import os
import time

from . import status as st
from .osutil import netns_id

STATUS_FILE_PERIOD_S = 1.0  # [s] status file refresh (heartbeat ages, uptimes)


class StatusMixin:
    """The Supervisor's status document, status file and status table."""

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
