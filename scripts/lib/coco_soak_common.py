"""What both halves of the soak (coco_soak.py's `run`, coco_soak_drive.py's `drive`) use:
the `soak: ` progress line on stderr and the p99 of the summaries."""
import sys


def log(msg):
    print("soak: " + msg, file=sys.stderr, flush=True)


def p99(values):
    if not values:
        return float("nan")
    v = sorted(values)
    return v[min(len(v) - 1, int(round(0.99 * (len(v) - 1))))]
