"""Chaos: `report`, the figures docs/reliability.md quotes, from a run's committed CSVs
(`python3 scripts/lib/coco_chaos.py report DIR`)."""
import csv
import os

from coco_chaos_common import _pct


def report(d, baseline_task=20):
    """Lines of figures from DIR/tasks.csv, faults.csv and samples.csv (gzip accepted)."""
    import gzip

    def rows(name):
        for p, opener in ((os.path.join(d, name), open), (os.path.join(d, name + ".gz"), gzip.open)):
            if os.path.exists(p):
                with opener(p, "rt") as f:
                    return list(csv.DictReader(f))
        return []

    tasks, faults, samples = rows("tasks.csv"), rows("faults.csv"), rows("samples.csv")
    out = []
    walls = [float(r["wall_s"]) for r in tasks]
    ok = sum(r["success"] == "1" for r in tasks)
    hangs = sum(r["exit"] == "-9" for r in tasks)
    out.append("tasks %d, succeeded %d, hung %d; wall p50 %.1f s, p99 %.1f s, max %.1f s" % (
        len(tasks), ok, hangs, _pct(walls, 0.5), _pct(walls, 0.99), max(walls or [0])))
    kinds = {}
    for f in faults:
        kinds[f["kind"]] = kinds.get(f["kind"], 0) + 1
    out.append("faults: " + ", ".join("%s %d" % kv for kv in sorted(kinds.items())))
    per = {}
    for f in faults:
        if f["kind"] == "kill":
            per[f["target"]] = per.get(f["target"], 0) + 1
    out.append("kills by process: " + ", ".join("%s %d" % kv for kv in sorted(per.items())))
    if tasks:
        span = (int(tasks[-1]["end_us"]) - int(tasks[0]["start_us"])) / 1e6
        out.append("run %.0f s (%.1f h); a kill every %.0f s on average" % (
            span, span / 3600, span / max(1, kinds.get("kill", 0))))
    windows = []
    for f in faults:
        if f["kind"] in ("disk_full", "pause"):
            end_kind = "disk_free" if f["kind"] == "disk_full" else "resume"
            end = next((g for g in faults if g["kind"] == end_kind and int(g["wall_us"]) >= int(f["wall_us"])
                        and (end_kind == "disk_free" or g["target"] == f["target"])), None)
            if end:
                windows.append((f["kind"], int(f["wall_us"]), int(end["wall_us"])))

    def touched(r, kind):
        a, b = int(r["start_us"]), int(r["end_us"])
        if kind == "kill":
            return any(f["kind"] == "kill" and a <= int(f["wall_us"]) <= b for f in faults)
        return any(k == kind and a <= w1 and b >= w0 for k, w0, w1 in windows)
    for kind, label in (("kill", "a SIGKILL during the task"), ("pause", "a pause during the task"),
                        ("disk_full", "the disk full during the task")):
        sel = [float(r["wall_s"]) for r in tasks if touched(r, kind)]
        if sel:
            out.append("tasks with %s: %d, wall p50 %.1f s, p99 %.1f s, max %.1f s" % (
                label, len(sel), _pct(sel, 0.5), _pct(sel, 0.99), max(sel)))
    clean = [float(r["wall_s"]) for r in tasks if not any(touched(r, k) for k in ("kill", "pause", "disk_full"))]
    if clean:
        out.append("tasks with none of them: %d, wall p50 %.1f s, p99 %.1f s, max %.1f s" % (
            len(clean), _pct(clean, 0.5), _pct(clean, 0.99), max(clean)))
    nets = [f for f in faults if f["kind"] == "net"]
    for i, f in enumerate(nets):
        end = int(nets[i + 1]["wall_us"]) if i + 1 < len(nets) else 1 << 62
        sel = [float(r["wall_s"]) for r in tasks if int(f["wall_us"]) <= int(r["start_us"]) < end]
        if sel:
            out.append("tasks started under [%s]: %d, wall p50 %.1f s, p99 %.1f s, max %.1f s" % (
                f["detail"], len(sel), _pct(sel, 0.5), _pct(sel, 0.99), max(sel)))
    # Memory, fds, threads from the sample after task `baseline_task` to the last, per process.
    n = len(tasks)
    base_n = min(baseline_task, max(1, n // 2))
    by = {}
    for s in samples:
        by.setdefault(s["process"], []).append(s)
    worst = {"rss": -1e9, "fds": -1e9, "threads": -1e9}
    for name, ss in sorted(by.items()):
        base = next((s for s in ss if int(s["tasks_done"]) >= base_n and s["why"] == "task"), None)
        if not base:
            continue
        last = ss[-1]
        g = 100.0 * (int(last["rss_kb"]) - int(base["rss_kb"])) / max(1, int(base["rss_kb"]))
        mx = max(int(s["rss_kb"]) for s in ss if int(s["tasks_done"]) >= base_n)
        out.append("%s: rss %d -> %d kB (%+.1f %%, max %d), fds %s -> %s, threads %s -> %s, restarts %s" % (
            name, int(base["rss_kb"]), int(last["rss_kb"]), g, mx, base["fds"], last["fds"], base["threads"],
            last["threads"], max(int(s["restarts"]) for s in ss)))
        if name != "logger":
            worst["rss"] = max(worst["rss"], g)
            worst["fds"] = max(worst["fds"], int(last["fds"]) - int(base["fds"]))
            worst["threads"] = max(worst["threads"], int(last["threads"]) - int(base["threads"]))
    out.append("stack (not the recorder) from task %d: rss growth max %+.1f %%, fd growth max %d, thread growth max %d"
               % (base_n, worst["rss"], worst["fds"], worst["threads"]))
    # Under kills the line above compares two instances of a process (a fresh one against one
    # that has worked). By instance: the instances (pids) that started from task base_n on,
    # split at the middle of the run by their start; the median start RSS and the median
    # peak RSS of each half. A leak shows as a later half that starts or peaks higher.
    import statistics
    mid = base_n + (n - base_n) / 2.0
    worst_peak = None
    for name, ss in sorted(by.items()):
        inst = {}
        for s in ss:
            if s["rss_kb"]:
                inst.setdefault(s["pid"], []).append((int(s["tasks_done"]), int(s["rss_kb"])))
        halves = ([], [])
        for v in inst.values():
            if v[0][0] >= base_n:
                halves[v[0][0] >= mid].append((v[0][1], max(x for _, x in v)))
        if len(halves[0]) < 2 or len(halves[1]) < 2:
            continue
        st = [statistics.median(a for a, _ in h) for h in halves]
        pk = [statistics.median(b for _, b in h) for h in halves]
        g = 100.0 * (pk[1] - pk[0]) / max(1.0, pk[0])
        out.append("%s by instance (%d + %d started from task %d, split at task %.0f): start rss median %.0f -> %.0f kB,"
                   " peak median %.0f -> %.0f kB (%+.1f %%)" % (name, len(halves[0]), len(halves[1]), base_n, mid,
                                                               st[0], st[1], pk[0], pk[1], g))
        if name != "logger":
            worst_peak = g if worst_peak is None else max(worst_peak, g)
    if worst_peak is not None:
        out.append("stack (not the recorder) by instance: peak rss growth max %+.1f %%" % worst_peak)
    return out
