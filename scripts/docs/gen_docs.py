#!/usr/bin/env python3
"""Regenerates every table and number of the docs that comes from measured data.

    scripts/docs/gen_docs.py            # rewrite the generated blocks in place
    scripts/docs/gen_docs.py --check    # exit 1 (and show the diff) if a doc differs

The data are committed under docs/data/<set>/ (each with a README.md saying which command, at
which commit, on which machine, made it): coco_bench's per-episode rows (episodes.csv.gz) and
the other tools' CSV files. A doc holds generated blocks and values:

    <!-- gen:bench SET[+SET...] section="Title of a summary.md section" -->
    ...
    <!-- /gen -->
    <!-- val:summary SET layout=all method=mcqa_comodel col=time_reduction_vs_baseline pct=1 -->47.3 %<!-- /val -->

Block kinds:
  bench SETS section=T     a section of coco_bench's summary.md for the sets' rows (merged:
                           build/bin/coco_bench merge --no-figures: the statistics are the
                           benchmark's own, bench/paper/src/bench.cpp)
  living SETS section=T    a section of living.md (living-in-a-home runs)
  scenario SET             the apartment listing: per method its detects, replans and times
  calibrations             the fitted values of config/priors/*_bench.yaml and *_housekeep.yaml
  shrink SET               the shrink table of bench/quality/choose_shrink.py's val episodes
  quality SET|FIG.csv      the Fig. 5 table (bench/quality/quality_curve.py's quality_curve.csv,
                           in a data set or a figure's CSV under docs/)
  prior_eval SET           coco_prior_eval's table of every candidate (its --csv file)
  soak SET                 scripts/soak.sh's summary.txt
  file SET NAME [code=1]   a committed text file as it is (e.g. a tool's table on stdout);
                           code=1 puts it in a code block
  csv SET NAME             a committed CSV file as a markdown table, its header the columns
  paper_table LABEL        a table of the paper (../shared/paper/coco-tamp.tex, by its \label)
  paper_apartment          the paper's real-world times (Sec. IV-B), one row per method
  c_a SET                  per detect cost scale c_a (SET/ca<N>/, bench/sweep/c_a_apartment.sh)
                           each method's replans, detects and time on the apartment
Value kinds:
  summary SETS layout= method= col= [pct=D | digits=D]   a cell of summary.csv
  living SETS layout= method= memory= tasks= col= [pct=D | digits=D]   a cell of living.csv
  count SETS [method=] [success=1] [layout=] [memory=]   a number of rows of episodes.csv

Standard library and PyYAML only (/usr/bin/python3); needs build/bin/coco_bench
(COCO_BUILD_DIR). ctest docs_tables runs --check, so a doc that says something its data do
not fails CI.
"""
import argparse
import csv
import difflib
import glob
import gzip
import io
import os
import re
import shlex
import shutil
import subprocess
import sys
import tempfile

import yaml

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DATA = os.path.join(ROOT, "docs", "data")
DOCS = ["docs/results.md", "docs/priors.md", "docs/reliability.md", "docs/evaluation.md",
        "docs/estimator.md", "docs/llm.md", "docs/planner.md"]
BLOCK = re.compile(r"(<!-- gen:(?P<spec>.*?) -->\n)(?P<body>.*?)(<!-- /gen -->)", re.S)
VALUE = re.compile(r"(<!-- val:(?P<spec>.*?) -->)(?P<body>.*?)(<!-- /val -->)", re.S)


class DocError(Exception):
    pass


def parse_spec(spec):
    words = shlex.split(spec)
    if not words:
        raise DocError("empty spec")
    kind, pos, kw = words[0], [], {}
    for w in words[1:]:
        if "=" in w:
            k, v = w.split("=", 1)
            kw[k] = v
        else:
            pos.append(w)
    return kind, pos, kw


class Data:
    """The committed data sets, with coco_bench's summaries of them computed once."""

    def __init__(self, build, tmp):
        self.build, self.tmp, self.reports = build, tmp, {}

    def path(self, name, *parts):
        p = os.path.join(DATA, name, *parts)
        if not os.path.exists(p):
            raise DocError(f"no {os.path.relpath(p, ROOT)} (committed data set '{name}')")
        return p

    def episodes_text(self, name):
        with gzip.open(self.path(name, "episodes.csv.gz"), "rt") as f:
            return f.read()

    def rows(self, sets):
        out = []
        for name in sets.split("+"):
            out += list(csv.DictReader(io.StringIO(self.episodes_text(name))))
        return out

    def report(self, sets):
        """coco_bench merge --no-figures of the sets: summary.md/.csv, paired.csv, living.*"""
        if sets in self.reports:
            return self.reports[sets]
        dirs = []
        for name in sets.split("+"):
            d = os.path.join(self.tmp, "in", name)
            os.makedirs(d, exist_ok=True)
            with open(os.path.join(d, "episodes.csv"), "w") as f:
                f.write(self.episodes_text(name))
            dirs.append(d)
        out = os.path.join(self.tmp, "out", sets)
        shutil.rmtree(out, ignore_errors=True)
        exe = os.path.join(self.build, "bin", "coco_bench")
        if not os.path.exists(exe):
            raise DocError(f"{exe} not built (cmake --build build --target coco_bench)")
        r = subprocess.run([exe, "merge", *dirs, "--out", out, "--no-figures"],
                           stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        if r.returncode != 0:
            raise DocError(f"coco_bench merge of {sets} failed: {r.stderr.strip()}")
        self.reports[sets] = out
        return out


def md_section(path, title):
    """The body of the section titled TITLE, with its subsections (up to the next heading of
    the same or a higher level)."""
    text = open(path).read()
    parts = re.split(r"^(#+ .*)$", text, flags=re.M)
    for i in range(1, len(parts), 2):
        if parts[i].lstrip("#").strip() == title:
            level = len(parts[i]) - len(parts[i].lstrip("#"))
            body = parts[i + 1]
            for j in range(i + 2, len(parts), 2):
                if len(parts[j]) - len(parts[j].lstrip("#")) <= level:
                    break
                body += parts[j] + parts[j + 1]
            return body.strip("\n") + "\n"
    heads = [parts[i].lstrip("#").strip() for i in range(1, len(parts), 2)]
    raise DocError(f"no section '{title}' in {os.path.basename(path)} (has: {heads})")


def fmt_value(v, kw):
    try:
        x = float(v)
    except ValueError:
        return v
    if "pct" in kw:
        return f"{100.0 * x:.{int(kw['pct'])}f} %"
    if "digits" in kw:
        return f"{x:.{int(kw['digits'])}f}"
    return v


def pick(rows, kw, keys):
    want = {k: kw[k] for k in keys if k in kw}
    hits = [r for r in rows if all(r.get(k) == v for k, v in want.items())]
    return hits


def code_block(text):
    return "```\n" + text.rstrip("\n") + "\n```\n"


def gen_block(data, spec):
    kind, pos, kw = parse_spec(spec)
    if kind in ("bench", "living"):
        if not pos or "section" not in kw:
            raise DocError(f"{kind} needs SETS and section=")
        out = data.report(pos[0])
        return md_section(os.path.join(out, "summary.md" if kind == "bench" else "living.md"),
                          kw["section"])
    if kind == "scenario":
        return scenario_table(data.rows(pos[0]))
    if kind == "calibrations":
        return calibration_table()
    if kind == "shrink":
        return shrink_table(data, pos[0])
    if kind == "quality":
        if pos and pos[0].endswith(".csv"):  # a figure's committed data, e.g. figures/fig5_quality_6r12s.csv
            path = os.path.join(ROOT, "docs", pos[0])
            if not os.path.exists(path):
                raise DocError(f"no docs/{pos[0]}")
            return quality_table(path)
        return quality_table(data.path(pos[0], "quality_curve.csv"))
    if kind == "prior_eval":
        return prior_eval_table(data.path(pos[0], "prior_eval.csv"))
    if kind == "soak":
        return code_block(open(data.path(pos[0], "summary.txt")).read())
    if kind == "file":
        text = open(data.path(pos[0], pos[1])).read()
        return code_block(text) if kw.get("code") == "1" else text
    if kind == "csv":
        with open(data.path(pos[0], pos[1]), newline="") as f:
            rows = list(csv.reader(f))
        if not rows:
            raise DocError(f"{pos[0]}/{pos[1]}: empty CSV")
        out = ["| " + " | ".join(rows[0]) + " |", "|" + "---|" * len(rows[0])]
        out += ["| " + " | ".join(r) + " |" for r in rows[1:]]
        return "\n".join(out) + "\n"
    if kind == "paper_table":
        return paper_table(pos[0])
    if kind == "paper_apartment":
        return paper_apartment()
    if kind == "c_a":
        return c_a_table(data, pos[0])
    raise DocError(f"unknown block kind '{kind}'")


def gen_value(data, spec):
    kind, pos, kw = parse_spec(spec)
    if kind in ("summary", "living"):
        out = data.report(pos[0])
        rows = list(csv.DictReader(open(os.path.join(out, f"{kind}.csv"))))
        keys = ["layout", "method", "memory", "tasks"]
        hits = pick(rows, kw, keys)
        if len(hits) != 1:
            raise DocError(f"{spec}: {len(hits)} rows match in {kind}.csv")
        col = kw.get("col")
        if col not in hits[0]:
            raise DocError(f"{spec}: no column '{col}' in {kind}.csv")
        return fmt_value(hits[0][col], kw)
    if kind == "count":
        rows = data.rows(pos[0])
        return str(len(pick(rows, kw, ["method", "success", "layout", "memory", "task_index"])))
    raise DocError(f"unknown value kind '{kind}'")


C_A_METHODS = [("baseline", "Baseline"), ("comodel", "Co-Model"), ("mcqa", "MCQA"),
               ("mcqa_comodel", "MCQA with Co-Model")]


def c_a_table(data, name):
    """One row per c_a (SET/ca<N>/episodes.csv.gz): replans, detects, time per method."""
    base = data.path(name)
    values = sorted(int(d[2:]) for d in os.listdir(base) if re.fullmatch(r"ca\d+", d))
    if not values:
        raise DocError(f"no ca<N>/ folder in docs/data/{name}")
    out = ["| c_a | " + " | ".join(label for _, label in C_A_METHODS) + " |",
           "|---|" + "---|" * len(C_A_METHODS)]
    for v in values:
        rows = data.rows(f"{name}/ca{v}")
        cells = []
        for m, _ in C_A_METHODS:
            hit = [r for r in rows if r["method"] == m]
            if len(hit) != 1:
                raise DocError(f"docs/data/{name}/ca{v}: {len(hit)} rows of {m}")
            r = hit[0]
            t = float(r["planning_s"]) + float(r["execution_s"])
            cells.append(f"{r['replans']} ({r['detects']} detects, {t:.0f} s)")
        out.append(f"| {v} | " + " | ".join(cells) + " |")
    return "\n".join(out) + "\n"


PAPER = os.path.join(ROOT, "..", "shared", "paper", "coco-tamp.tex")


def paper_text():
    if not os.path.exists(PAPER):
        raise DocError(f"{PAPER} missing (the paper, read-only input beside the repository)")
    return open(PAPER).read()


def latex_cell(c):
    c = re.sub(r"\\textbf\{(.*?)\}", r"\1", c.strip())
    c = c.replace("$", "").replace("\\pm", "±").replace("\\hline", "").strip()
    return re.sub(r"\s+", " ", c)


def paper_table(label):
    """The tabular of the table* whose \\label is `label`, as Markdown (the paper's numbers)."""
    tex = paper_text()
    at = tex.find("\\label{" + label + "}")
    if at < 0:
        raise DocError(f"no \\label{{{label}}} in the paper")
    start = tex.rfind("\\begin{tabular}", 0, at)
    end = tex.find("\\end{tabular}", start)
    body = tex[tex.find("}", tex.find("}", start) + 1) + 1:end]
    rows = [r for r in (latex_cell(x) for x in body.split("\\\\")) if r]
    out = []
    for i, r in enumerate(rows):
        cells = [latex_cell(c) for c in r.split("&")]
        if i == 0:
            cells = [""] + cells[1:]
        out.append("| " + " | ".join(("**%s**" % c) if (j == 0 and i > 0) else c
                                     for j, c in enumerate(cells)) + " |")
        if i == 0:
            out.append("|" + "---|" * len(cells))
    return "\n".join(out) + "\n"


def paper_apartment():
    m = re.search(r"Baseline: (\d+) seconds, Co-Model: (\d+) seconds, and MCQA with Co-Model: (\d+) seconds",
                  paper_text())
    if not m:
        raise DocError("the paper's real-world times (Sec. IV-B) not found")
    return ("| method | the paper (real HSR) [s] |\n|---|---|\n"
            f"| Baseline | {m.group(1)} |\n| Co-Model | {m.group(2)} |\n| MCQA with Co-Model | {m.group(3)} |\n")


def scenario_table(rows):
    out = ["| method | success | replans | detects | planning [s] | execution [s] | time [s] |",
           "|---|---|---|---|---|---|---|"]
    names = {"baseline": "Baseline", "comodel": "Co-Model", "lgbu": "LGBU", "mcqa": "MCQA",
             "mcqa_comodel": "MCQA with Co-Model", "mcqa_lgbu": "MCQA with LGBU", "oracle": "Oracle (reference)"}
    for r in rows:
        t = float(r["planning_s"]) + float(r["execution_s"])
        out.append(f"| {names.get(r['method'], r['method'])} | {r['success']} | {r['replans']} | "
                   f"{r['detects']} | {float(r['planning_s']):.2f} | {float(r['execution_s']):.1f} | {t:.1f} |")
    return "\n".join(out) + "\n"


def calibration_table():
    out = ["| file | level | a | b | w | shrink | calibrated | as is | uniform | questions |",
           "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |"]
    for path in sorted(glob.glob(os.path.join(ROOT, "config", "priors", "*_*.yaml"))):
        name = os.path.basename(path)[:-5]
        if name == "candidates":
            continue
        c = yaml.safe_load(open(path))
        f = c.get("fit", {})
        for i, level in enumerate(("room", "surface")):
            l = c[level]
            out.append("| %s | %s | %g | %g | %g | %s | %.3f | %.3f | %.3f | %d |" % (
                name if i == 0 else "", level, l["model_exponent"], l["base_rate_exponent"],
                l["uniform_weight"], f"{c.get('shrink', 0):g}" if i == 0 else "",
                f.get(f"{level}_ll", float("nan")), f.get(f"{level}_ll_model", float("nan")),
                f.get(f"{level}_ll_uniform", float("nan")), f.get(f"{level}_questions", 0)))
    return "\n".join(out) + "\n"


def shrink_table(data, name):
    """bench/quality/choose_shrink.py's table, recomputed from its committed episodes."""
    out = data.report(name)
    summary = {(r["layout"], r["method"]): r for r in csv.DictReader(open(os.path.join(out, "summary.csv")))}
    levels, methods, layouts = set(), set(), set()
    prefix = ""
    for (l, m) in summary:
        hit = re.match(r"^(.*)@((?:standin_)?)shrink(.+)$", m)
        if hit and l != "all":
            methods.add(hit.group(1))
            prefix = hit.group(2)
            levels.add(float(hit.group(3)))
            layouts.add(l)
    rows = ["| shrink | mean reduction vs the same method without a prior (val) | vs Baseline | "
            "cells significantly slower than Baseline | cells |", "|---|---|---|---|---|"]
    for lam in sorted(levels):
        rel, red, slower = [], [], 0
        for l in sorted(layouts):
            for m in sorted(methods):
                s = summary.get((l, f"{m}@{prefix}shrink{lam:g}"))
                s1 = summary.get((l, f"{m}@{prefix}shrink1"))
                if not s or s["time_reduction_vs_baseline"] == "":
                    continue
                red.append(float(s["time_reduction_vs_baseline"]))
                if s1:
                    rel.append(1.0 - float(s["time_mean_s"]) / float(s1["time_mean_s"]))
                mu, ci = s["time_vs_baseline_mean_s"], s["time_vs_baseline_ci_s"]
                if mu and ci and float(mu) - float(ci) > 0:
                    slower += 1
        avg = lambda v: sum(v) / len(v) if v else float("nan")
        rows.append(f"| {lam:g} | {100 * avg(rel):.1f} % | {100 * avg(red):.1f} % | {slower} | {len(red)} |")
    return "\n".join(rows) + "\n"


# quality_curve.py's prior names, as the Fig. 5 table shows them.
QUALITY_LABELS = {"gemma": "Gemma-3-270M, 4 examples", "smollm2": "SmolLM2-135M, 4 examples",
                  "base_rate": "base rate (train objects)", "product": "Gemma x base rate"}


def quality_label(prior):
    hit = re.match(r"^standin_q([0-9.]+)$", prior)
    if hit:
        return f"stand-in q {float(hit.group(1)):g} (reference)"
    return QUALITY_LABELS.get(prior, prior)


def signed(v, digits=1):
    """+1.2 / -1.2, and 0.0 for what rounds to zero (never -0.0)."""
    s = f"{v:+.{digits}f}"
    return f"{0:.{digits}f}" if float(s) == 0 else s


def quality_table(path):
    rows = list(csv.DictReader(open(path)))
    priors = []
    for r in rows:
        if r["prior"] not in priors:
            priors.append(r["prior"])
    def cell(p, m, cal):
        hit = [r for r in rows if r["prior"] == p and r["method"] == m and r["calibrated"] == str(cal)]
        if not hit or hit[0]["time_vs_baseline_mean_s"] == "":
            return "-"
        h = hit[0]
        s = f"{signed(float(h['time_vs_baseline_mean_s']))} ± {float(h['time_vs_baseline_ci_s'] or 'nan'):.1f}"
        if cal and m == "mcqa" and h.get("shrink"):
            s += f" ({float(h['shrink']):g})"
        return s
    out = ["| prior (6r12s) | surface / room gain share | MCQA as is [s] | MCQA calibrated [s] (shrink) | "
           "MCQA with Co-Model as is [s] | calibrated [s] |", "| --- | --- | --- | --- | --- | --- |"]
    for p in priors:
        r = next(x for x in rows if x["prior"] == p)
        out.append(f"| {quality_label(p)} | {float(r['surface_gain_share']):.2f} / {float(r['room_gain_share']):.2f} | "
                   f"{cell(p, 'mcqa', 0)} | {cell(p, 'mcqa', 1)} | {cell(p, 'mcqa_comodel', 0)} | {cell(p, 'mcqa_comodel', 1)} |")
    return "\n".join(out) + "\n"


def prior_eval_table(path):
    rows = list(csv.DictReader(open(path)))
    cols = [("prior", "prior"), ("surface_gain_share", "surface gain share"), ("surface_top1", "surface top-1"),
            ("surface_kl", "surface KL"), ("room_gain_share", "room gain share"), ("room_top1", "room top-1"),
            ("room_kl", "room KL"), ("s_per_question_first", "s / question, first pass"),
            ("s_per_question_cached", "s / question, cached"), ("http_calls", "HTTP calls"), ("fallbacks", "fallbacks")]
    have = [c for c in cols if c[0] in rows[0]] if rows else cols
    out = ["| " + " | ".join(h for _, h in have) + " |", "|" + "---|" * len(have)]
    for r in rows:
        out.append("| " + " | ".join(r[k] for k, _ in have) + " |")
    return "\n".join(out) + "\n"


def regenerate(text, data, where):
    def block(m):
        try:
            body = gen_block(data, m.group("spec"))
        except DocError as e:
            raise DocError(f"{where}: gen:{m.group('spec')}: {e}")
        return m.group(1) + body + m.group(4)

    def value(m):
        try:
            body = gen_value(data, m.group("spec"))
        except DocError as e:
            raise DocError(f"{where}: val:{m.group('spec')}: {e}")
        return m.group(1) + body + m.group(4)

    return VALUE.sub(value, BLOCK.sub(block, text))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--check", action="store_true", help="do not write; exit 1 if a doc differs")
    ap.add_argument("--build", default=os.environ.get("COCO_BUILD_DIR", os.path.join(ROOT, "build")))
    ap.add_argument("docs", nargs="*", default=DOCS, help="docs to regenerate (default: %(default)s)")
    a = ap.parse_args()
    bad = 0
    with tempfile.TemporaryDirectory() as tmp:
        data = Data(a.build, tmp)
        for rel in a.docs:
            path = os.path.join(ROOT, rel)
            text = open(path).read()
            try:
                new = regenerate(text, data, rel)
            except DocError as e:
                print(f"gen_docs: {e}", file=sys.stderr)
                return 2
            if new == text:
                continue
            if a.check:
                bad += 1
                sys.stdout.writelines(difflib.unified_diff(
                    text.splitlines(True), new.splitlines(True), f"{rel} (committed)", f"{rel} (from docs/data)"))
            else:
                with open(path, "w") as f:
                    f.write(new)
                print(f"gen_docs: rewrote {rel}", file=sys.stderr)
    if bad:
        print(f"gen_docs: {bad} doc(s) differ from what their data say: run scripts/docs/gen_docs.py",
              file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
