"""The OS calls of the supervisor: prctl (the death signal, the child subreaper), process
groups (alive, signalled), a pid's group from /proc, the network namespace, and an exit
status in words."""

import ctypes
import os
import signal
from typing import Optional

PR_SET_PDEATHSIG = 1
PR_SET_CHILD_SUBREAPER = 36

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
