"""Status of a launch set: the JSON status file and the human-readable table.

Pure functions over plain dicts so the format is the same for the file, SIGUSR1 and
--status-period.
"""

import json
import os
import re
import tempfile
from typing import List, Optional, Tuple

# coco_ping --mode sub prints one line per message:
#   received COCO_HEARTBEAT coco_lcm.heartbeat_t from NAME pid=123 seq=45
HEARTBEAT_LINE = re.compile(r"\bfrom (\S+) pid=(-?\d+) seq=(-?\d+)")


def parse_heartbeat(line: str) -> Optional[Tuple[str, int, int]]:
    """(process name, pid, seq) from a heartbeat listener line, or None."""
    m = HEARTBEAT_LINE.search(line)
    if not m:
        return None
    return m.group(1), int(m.group(2)), int(m.group(3))


def write_json_atomic(path: str, doc: dict) -> None:
    """Readers never see a half-written file: write a temp file, then rename over."""
    d = os.path.dirname(path) or "."
    os.makedirs(d, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".status.", dir=d)
    try:
        with os.fdopen(fd, "w", encoding="utf-8") as f:
            json.dump(doc, f, indent=2, sort_keys=False)
            f.write("\n")
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def _age(seconds) -> str:
    if seconds is None:
        return "-"
    if seconds < 100:
        return f"{seconds:.1f} s"
    if seconds < 6000:
        return f"{seconds / 60:.1f} min"
    return f"{seconds / 3600:.1f} h"


def _exit(last) -> str:
    if not last:
        return "-"
    return last["signal"] if last.get("signal") else f"code {last['code']}"


def format_table(doc: dict) -> List[str]:
    """Lines (without the name prefix) of the status table for one status document."""
    head = (f"{doc['launch']}: {doc['state']}, up {_age(doc['uptime_s'])}, "
            f"{'isolated netns' if doc['isolated'] else 'host netns'}, "
            f"heartbeat monitor {doc['heartbeat_monitor']}")
    rows = [("NAME", "STATE", "PID", "RESTARTS", "UP", "LAST EXIT", "HEARTBEAT")]
    for p in doc["processes"]:
        limit = "inf" if p["max_restarts"] < 0 else str(p["max_restarts"])
        if doc["heartbeat_monitor"] != "running":
            hb = "n/a"
        elif p["heartbeat_age_s"] is None:
            hb = "none yet"
        else:
            hb = f"{_age(p['heartbeat_age_s'])} ago (seq {p['heartbeat_seq']})"
        state = p["state"] + (" (gave up)" if p["gave_up"] else "")
        rows.append((p["name"], state, str(p["pid"] or "-"),
                     f"{p['restarts']} ({p.get('restarts_in_row', 0)}/{limit} in a row)",
                     _age(p["uptime_s"]), _exit(p["last_exit"]), hb))
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    lines = [head]
    for r in rows:
        lines.append("  " + "  ".join(c.ljust(w) for c, w in zip(r, widths)).rstrip())
    return lines
