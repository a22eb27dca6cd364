"""The soak's `drive`: what it samples from /proc and the disk: a process group's RSS, fds,
threads and CPU, and the bytes of the state folder's cache, snapshots and recording."""
import os

CLK_TCK = os.sysconf("SC_CLK_TCK")


def pgroup_stat_lines(pgid):
    """(pid, the text of /proc/PID/stat) of every live process in process group `pgid`."""
    out = []
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open("/proc/%s/stat" % d) as f:
                st = f.read()
            if int(st[st.rfind(")") + 2:].split()[2]) == pgid:  # field 5: pgrp
                out.append((int(d), st))
        except (OSError, ValueError, IndexError):
            continue
    return out


def proc_group_stats(pgid):
    """RSS [kB], fds, threads, CPU [s] summed over the process group (the model servers are
    a shell and its children)."""
    rss = fds = threads = 0
    cpu = 0.0
    pids = []
    for pid, st in pgroup_stat_lines(pgid):
        try:
            fields = st[st.rfind(")") + 2:].split()
            cpu += (int(fields[11]) + int(fields[12])) / CLK_TCK
            threads += int(fields[17])
            with open("/proc/%s/status" % pid) as f:
                for line in f:
                    if line.startswith("VmRSS:"):
                        rss += int(line.split()[1])
            fds += len(os.listdir("/proc/%s/fd" % pid))
            pids.append(pid)
        except (FileNotFoundError, ProcessLookupError, PermissionError, IndexError, ValueError):
            continue
    return {"rss_kb": rss, "fds": fds, "threads": threads, "cpu_s": cpu, "pids": len(pids)}


def file_bytes(path):
    """Size of a file, 0 if it is gone: the stack renames its snapshot temp files into place
    while the sampler lists the folder."""
    try:
        return os.path.getsize(path)
    except FileNotFoundError:
        return 0


def dir_bytes(path):
    return sum(file_bytes(os.path.join(dp, f)) for dp, _, files in os.walk(path) for f in files)


def disk_usage(plan):
    state = plan.get("sdir", plan["state"])
    names = os.listdir(state)
    cache = sum(file_bytes(os.path.join(state, f)) for f in names if f.startswith("llm_cache.sqlite"))
    snaps = sum(file_bytes(os.path.join(state, f)) for f in names
                if f.startswith("estimator.snapshot") or f.startswith("executor.json"))
    lcmlog = dir_bytes(os.path.join(state, "lcmlog"))
    launch_log = os.path.getsize(plan["launch_log"]) if os.path.exists(plan["launch_log"]) else 0
    return {"cache_bytes": cache, "snapshot_bytes": snaps, "lcmlog_bytes": lcmlog,
            "launch_log_bytes": launch_log}
