"""What a launch file becomes once config.py has loaded and validated it: LaunchSpec,
ProcessSpec and their parts (dataclasses), the defaults of their keys, and LaunchError."""

import re
import signal
from dataclasses import dataclass, field
from typing import Dict, List, Optional

DEFAULT_HEARTBEAT_CHANNEL = "COCO_HEARTBEAT"
DEFAULT_GRACE_S = 5.0
DEFAULT_MAX_RESTARTS = 5
DEFAULT_READY_TIMEOUT_S = 30.0


class LaunchError(Exception):
    """Bad launch file or bad flags: the message says where and what to change."""


@dataclass
class Backoff:
    initial_s: float = 0.5     # [s] delay before the first restart
    max_s: float = 10.0        # [s] the delay doubles per consecutive failure up to this
    reset_after_s: float = 10.0  # [s] a run at least this long resets the delay to initial_s


@dataclass
class Ready:
    kind: str = "none"         # none | after | log | heartbeat
    after_s: float = 0.0       # [s] for kind == after
    log: Optional[re.Pattern] = None  # for kind == log: first matching output line
    timeout_s: float = DEFAULT_READY_TIMEOUT_S  # [s] not ready by then = failed start

    def describe(self) -> str:
        if self.kind == "after":
            return f"after {self.after_s:g} s"
        if self.kind == "log":
            return f"log /{self.log.pattern}/"
        if self.kind == "heartbeat":
            return "heartbeat"
        return "at start"


@dataclass
class ProcessSpec:
    name: str
    argv: List[str]
    env: Dict[str, Optional[str]]  # launch env + process env; None = unset the variable
    cwd: str
    restart: str = "on-failure"
    max_restarts: int = DEFAULT_MAX_RESTARTS  # -1 = unlimited
    backoff: Backoff = field(default_factory=Backoff)
    ready: Ready = field(default_factory=Ready)
    required: bool = False
    oneshot: bool = False
    grace_s: float = DEFAULT_GRACE_S  # [s] between the stop signal and SIGKILL
    stop_signal: int = signal.SIGTERM
    heartbeat_name: str = ""
    # [s] the watchdog: a running process whose last heartbeat is older than this (a hang, or
    # a SIGSTOP) is SIGKILLed and restarted under its policy; 0 = no watchdog
    heartbeat_timeout_s: float = 0.0
    line: int = 0              # line of the entry in the launch file (for messages)


@dataclass
class HeartbeatSpec:
    monitor: str = "auto"      # auto | on | off
    channel: str = DEFAULT_HEARTBEAT_CHANNEL
    argv: List[str] = field(default_factory=list)


@dataclass
class LaunchSpec:
    name: str
    path: str
    root: str
    build: str
    env: Dict[str, Optional[str]]
    grace_s: float
    heartbeat: HeartbeatSpec
    processes: List[ProcessSpec]
