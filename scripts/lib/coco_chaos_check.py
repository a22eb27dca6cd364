"""Chaos: what must hold, from the supervisor's log and the task rows (after the run):
`check_log` (acknowledged state across restarts) and `summarize` (the chaos: line and the
lines that explain it)."""
import re

from coco_chaos_common import _pct

_LINE = re.compile(r"^(\S+)\s*\| (.*)$")
_PUBLISHED = re.compile(r"belief seq=(\d+) of episode '([^']*)' saved and published")
_RESTORED = re.compile(r"restored belief seq=(\d+) of episode '([^']*)'")
_COMMAND = re.compile(r"\] command (\d+): (.*)$")
_EP_RESTORED = re.compile(r"next command id (\d+)")


def check_log(path):
    """Acknowledged state across restarts, from the nodes' own lines in the supervisor's log:
      estimator  every instance's first belief of an episode is never older (seq) than the
                 last one the previous instance published of it;
      executor   a command id is never sent for two different actions (a restart from an
                 older state would reuse ids), and a restored next id is above every id sent.
    Returns a dict of counts and the list of findings (each names the lines)."""
    est_prev = None          # (episode, seq) last published by the previous estimator instance
    est_last = None
    est_first_checked = True
    ex_prev_max = 0          # highest command id sent by previous executor instances
    ex_cmds = {}             # command id -> the action it was first sent for
    ex_max = 0
    ex_started = False
    res = {"estimator_restarts": 0, "belief_restored": 0, "executor_restarts": 0, "episode_restored": 0,
           "gave_up": 0, "watchdog": 0, "write_failures": {}, "findings": [], "lost": []}
    try:
        f = open(path, errors="replace")
    except FileNotFoundError:
        res["findings"].append("no log %s" % path)
        return res
    with f:
        for n, line in enumerate(f, 1):
            m = _LINE.match(line.rstrip("\n"))
            if not m:
                continue
            who, text = m.group(1), m.group(2)
            if who == "coco-launch":
                if "gave up after" in text:
                    res["gave_up"] += 1
                    res["findings"].append("line %d: %s" % (n, text))
                if "no heartbeat for" in text:
                    res["watchdog"] += 1
                continue
            if re.search(r"No space left|ENOSPC|disk is full|database or disk is full", text):
                res["write_failures"][who] = res["write_failures"].get(who, 0) + 1
            if who == "estimator":
                if "] coco_estimator: method " in text:  # a new instance
                    if est_last is not None or est_prev is not None:
                        res["estimator_restarts"] += 1
                    est_prev = est_last if est_last is not None else est_prev
                    est_last = None
                    est_first_checked = False
                    continue
                r = _RESTORED.search(text)
                if r:
                    res["belief_restored"] += 1
                p = _PUBLISHED.search(text)
                if p:
                    seq, ep = int(p.group(1)), p.group(2)
                    if not est_first_checked and est_prev is not None:
                        est_first_checked = True
                        if ep == est_prev[0] and seq < est_prev[1]:
                            res["lost"].append(
                                "line %d: estimator restarted with belief seq=%d of '%s', older than the "
                                "seq=%d published before the restart" % (n, seq, ep, est_prev[1]))
                    est_last = (ep, seq)
            elif who == "executor":
                if "] ready on " in text:
                    if ex_started:
                        res["executor_restarts"] += 1
                    ex_started = True
                    ex_prev_max = max(ex_prev_max, ex_max)
                    continue
                r = _EP_RESTORED.search(text)
                if r and ("restored episode" in text or "had finished" in text):
                    res["episode_restored"] += 1
                    if int(r.group(1)) <= ex_prev_max:
                        res["lost"].append(
                            "line %d: executor restored next command id %s, but command %d was already sent"
                            % (n, r.group(1), ex_prev_max))
                c = _COMMAND.search(text)
                if c:
                    cid, what = int(c.group(1)), c.group(2).strip()
                    # The same id for the same action is a re-send (a restored in-flight
                    # command); for another action it is a reused id.
                    if cid in ex_cmds and ex_cmds[cid] != what:
                        res["lost"].append(
                            "line %d: executor sent command id %d for '%s'; it was '%s' before"
                            % (n, cid, what, ex_cmds[cid]))
                    ex_cmds.setdefault(cid, what)
                    ex_max = max(ex_max, cid)
    return res


def summarize(chaos, rows, status, launch_log, rss_growth, fd_growth, thread_growth=0):
    """The chaos summary line and the lines that explain it."""
    res = check_log(launch_log)
    faults = list(chaos.rows)
    n = len(rows)
    ok = sum(r["success"] for r in rows)
    hangs = sum(1 for r in rows if r["exit"] == -9)
    procs = (status or {}).get("processes", [])
    restarts = sum(p["restarts"] for p in procs if p["name"] != "soak")
    # The status file says who is given up on now; the log every give-up (the same ones, or
    # more if the status is gone).
    gave_up = max(sum(1 for p in procs if p.get("gave_up")), res["gave_up"])
    dropped = passed = 0
    for _, d, p in chaos.loss_by_phase:
        dropped, passed = d, p  # cumulative
    loss_pct = 100.0 * dropped / max(1, dropped + passed)
    lost = len(chaos.state_problems) + len(res["lost"])
    walls = [r["wall_s"] for r in rows]
    line = ("chaos: tasks=%d success=%d kills=%d restarts=%d loss_pct=%.1f snapshots_lost=%d p99_task_s=%.1f"
            " hangs=%d pauses=%d gave_up=%d rss_growth_pct=%.1f fd_growth=%d thread_growth=%d"
            % (n, ok, chaos.kills, restarts, loss_pct, lost, _pct(walls, 0.99), hangs, chaos.pauses, gave_up,
               rss_growth, fd_growth, thread_growth))
    extra = []
    # Task times by what happened during the task.
    def during(r, kinds):
        return any(r["start_us"] <= f["wall_us"] <= r["end_us"] and f["kind"] in kinds for f in faults)
    disk = [f for f in faults if f["kind"] in ("disk_full", "disk_free")]
    def in_disk(r):
        if len(disk) < 2:
            return False
        return r["start_us"] <= disk[1]["wall_us"] and r["end_us"] >= disk[0]["wall_us"]
    groups = [("killed during", lambda r: during(r, ("kill",))),
              ("paused during", lambda r: during(r, ("pause",))),
              ("disk full during", in_disk),
              ("untouched", lambda r: not during(r, ("kill", "pause")) and not in_disk(r))]
    for label, pred in groups:
        sel = [r for r in rows if pred(r)]
        if sel:
            w = [r["wall_s"] for r in sel]
            extra.append("tasks %s: %d, %d succeeded, wall p50 %.1f s, p99 %.1f s, max %.1f s" % (
                label, len(sel), sum(r["success"] for r in sel), _pct(w, 0.5), _pct(w, 0.99), max(w)))
    # Network phases: the loss measured in each and the task times of tasks started in it.
    prev_d = prev_p = 0
    for label, d, p in chaos.loss_by_phase:
        extra.append("network %s: %d of %d packets dropped (%.2f %%)" % (
            label, d - prev_d, (d - prev_d) + (p - prev_p), 100.0 * (d - prev_d) / max(1, d - prev_d + p - prev_p)))
        prev_d, prev_p = d, p
    nets = [f for f in faults if f["kind"] == "net"]
    for i, f in enumerate(nets):
        end = nets[i + 1]["wall_us"] if i + 1 < len(nets) else float("inf")
        sel = [r["wall_s"] for r in rows if f["wall_us"] <= r["start_us"] < end]
        if sel:
            extra.append("tasks started under [%s]: %d, wall p50 %.1f s, p99 %.1f s" % (
                f["detail"], len(sel), _pct(sel, 0.5), _pct(sel, 0.99)))
    extra.append("netem: %s" % chaos.netem_line)
    by_target = {}
    for f in faults:
        if f["kind"] == "kill":
            by_target[f["target"]] = by_target.get(f["target"], 0) + 1
    extra.append("kills by process: %s" % (", ".join("%s %d" % kv for kv in sorted(by_target.items())) or "none"))
    extra.append("restarts by process: %s" % ", ".join("%s %d" % (p["name"], p["restarts"]) for p in procs
                                                      if p["name"] != "soak"))
    extra.append("restored: estimator %d restart(s), %d belief(s) restored; executor %d restart(s), %d episode "
                 "state(s) restored; supervisor watchdog kills %d" % (
                     res["estimator_restarts"], res["belief_restored"], res["executor_restarts"],
                     res["episode_restored"], res["watchdog"]))
    extra.append("disk-full errors reported by: %s" % (
        ", ".join("%s %d line(s)" % kv for kv in sorted(res["write_failures"].items())) or "nobody"))
    for p in chaos.state_problems:
        extra.append("state file problem: %s" % p)
    for f in res["lost"]:
        extra.append("acknowledged state lost: %s" % f)
    for f in res["findings"]:
        extra.append("finding: %s" % f)
    failed = [r for r in rows if not r["success"]]
    for r in failed[:20]:
        extra.append("failed task %d (%s, exit %s, %.0f s)" % (r["task"], r["target"], r["exit"], r["wall_s"]))
    # What must hold whatever the success count: no hang, nothing acknowledged lost, no give-up.
    held = hangs == 0 and lost == 0 and gave_up == 0
    return line, extra, held
