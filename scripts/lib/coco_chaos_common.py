"""What the chaos modules (coco_chaos*.py) share: the stack's process names, the state
files a restart restores, the network settings' keys, the `chaos: ` log line and the
percentile of the summaries."""
import sys

STACK = ["logger", "models", "gateway", "sim", "estimator", "planner", "executor"]
# The state a process restores after a restart, in the stack's state folder.
STATE_FILES = {"estimator": "estimator.snapshot", "executor": "executor.json"}
NET_KEYS = ("loss_pct", "delay_ms", "jitter_ms", "duplicate_pct", "reorder_pct")


def log(msg):
    print("chaos: " + msg, file=sys.stderr, flush=True)


def _pct(values, q):
    if not values:
        return float("nan")
    v = sorted(values)
    return v[min(len(v) - 1, int(round(q * (len(v) - 1))))]
