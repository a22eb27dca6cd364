"""Helpers shared by the benchmark drivers in bench/quality (no third-party imports)."""
import csv
import os
import re
import subprocess
import sys

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def log(tool, msg):
    print(f"{tool}: {msg}", file=sys.stderr, flush=True)


def run(tool, cmd, capture=False):
    """Runs a command from the repository root; exits naming it if it fails."""
    log(tool, "$ " + " ".join(cmd))
    r = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE if capture else sys.stderr,
                       stderr=sys.stderr, text=True)
    if r.returncode != 0:
        raise SystemExit(f"{tool}: command failed ({r.returncode}): {' '.join(cmd)}")
    return r.stdout if capture else ""


def _yaml_scalar(v):
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    return '"' + str(v).replace('"', '\\"') + '"'


def write_overlay(tool, path, values):
    """Writes a config overlay (stacked after the configs it changes: --config BASE --config
    PATH) from a nested dict of sections and keys; every key must exist in the stack, so a
    typo is an error when the tool reads it, not a silent no-op."""
    lines = [f"# written by {tool}"]

    def emit(d, indent):
        for k, v in d.items():
            if isinstance(v, dict):
                lines.append(" " * indent + f"{k}:")
                emit(v, indent + 2)
            elif isinstance(v, (list, tuple)):
                lines.append(" " * indent + f"{k}: [" + ", ".join(_yaml_scalar(x) for x in v) + "]")
            else:
                lines.append(" " * indent + f"{k}: {_yaml_scalar(v)}")
    emit(values, 0)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def config_args(files):
    """--config F1 --config F2 ... for a list of stacked config files."""
    out = []
    for f in files:
        out += ["--config", f]
    return out


def config_values(build, files, bench=True):
    """The merged values of stacked config files as coco_bench sees them (with config/bench.yaml
    after the first file when `bench`): {dotted key: value text} from its --print-config."""
    cmd = [os.path.join(build, "bin", "coco_bench"), *config_args(files), "--print-config"]
    if not bench:
        cmd += ["--bench-config", ""]
    r = subprocess.run(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if r.returncode != 0:
        raise SystemExit(f"coco_bench --print-config failed: {r.stderr.strip()}")
    out = {}
    for line in r.stdout.splitlines():
        key, _, rest = line.partition(": ")
        out[key] = rest.rsplit("  # ", 1)[0].strip().strip('"')
    return out


def set_shrink(path, value, note):
    """Sets the top-level shrink and shrink_note of a calibration file in place."""
    text = open(path).read()
    line = f"shrink: {value:g}   # lambda: final mix with uniform, chosen on val episodes"
    text, n = re.subn(r"^shrink:[^\n]*$", line, text, count=1, flags=re.M)
    if n == 0:
        text = text.replace("\nfit:\n", f"\n{line}\nfit:\n", 1)
    note_line = "shrink_note: " + '"' + note.replace('"', "'") + '"'
    text, n = re.subn(r"^shrink_note:[^\n]*$", note_line, text, count=1, flags=re.M)
    if n == 0:
        text = text.replace("\nfit:\n", f"\n{note_line}\nfit:\n", 1)
    with open(path, "w") as f:
        f.write(text)


def read_summary(path):
    with open(path) as f:
        return {(r["layout"], r["method"]): r for r in csv.DictReader(f)}
