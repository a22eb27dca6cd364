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


def write_config(tool, path, base, llm):
    """Writes a copy of the stack config `base` with some llm keys replaced (each key must
    already be in its llm section, so a typo is an error, not a silent no-op)."""
    text = open(os.path.join(ROOT, base)).read()
    a = text.index("\nllm:\n") + 1
    b = text.index("\nestimator:\n") + 1
    section = text[a:b]
    for key, val in llm.items():
        pat = re.compile(r"^(  " + re.escape(key) + r":)[^\n]*$", re.M)
        if not pat.search(section):
            raise SystemExit(f"{tool}: {base} has no llm.{key}")
        section = pat.sub(lambda m: f"  {key}: {val}", section, count=1)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as f:
        f.write(text[:a] + section + text[b:])


def llm_key(path, key):
    """The value of llm.<key> in a stack config (the text after the colon, unquoted)."""
    text = open(os.path.join(ROOT, path)).read()
    a = text.index("\nllm:\n") + 1
    b = text.index("\nestimator:\n") + 1
    m = re.search(r"^  " + re.escape(key) + r":\s*([^#\n]*)", text[a:b], re.M)
    if not m:
        raise SystemExit(f"no llm.{key} in {path}")
    return m.group(1).strip().strip('"')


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
