#!/usr/bin/env python3
"""Where is the raw embedding cosine 'neutral' for co-location? (estimator.sim_offset)

For every pair of Housekeep objects: the raw cosine of the all-MiniLM-L6-v2 embeddings of
their names (the gateway's embedding model, run in-process with modules/llm/model_servers's loader)
and the co-location lift of their human placement distributions, lift = K * sum_x p_i(x) p_j(x)
over K locations (rooms, receptacle types or room|receptacle pairs; p from the annotators'
"correct" votes). Prints lift per cosine decile, the correlation, and the mean cosine (the
offset that makes the average pair neutral: sim' = 0).

    .venv/bin/python modules/estimator/tools/measure_similarity_offset.py \
        --housekeep ../shared/housekeep/housekeep_rankings.csv [--level room|receptacle|pair]

Results (2026-12-13) are in docs/estimator.md.
"""
import argparse
import csv
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "llm", "server"))
from embed_server import Embedder, load_model  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--housekeep", required=True, help="housekeep_rankings.csv")
    ap.add_argument("--level", default="room", choices=["room", "receptacle", "pair"])
    args = ap.parse_args()
    rows = list(csv.DictReader(open(args.housekeep)))
    key = (lambda r: r["room"] + "|" + r["receptacle"]) if args.level == "pair" else (
        lambda r: r[args.level])
    objs = sorted({r["object"] for r in rows})
    locs = sorted({key(r) for r in rows})
    oi = {o: i for i, o in enumerate(objs)}
    li = {x: i for i, x in enumerate(locs)}
    p = np.zeros((len(objs), len(locs)))
    for r in rows:
        p[oi[r["object"]], li[key(r)]] += sum(1 for k in range(10) if int(r["a%d" % k]) > 0)
    p /= p.sum(1, keepdims=True)
    tok, sess = load_model(threads=1)
    e = np.array(Embedder(tok, sess).embed([o.replace("_", " ") for o in objs])[0])
    e /= np.linalg.norm(e, axis=1, keepdims=True)
    iu = np.triu_indices(len(objs), 1)
    c = (e @ e.T)[iu]
    lift = ((p @ p.T) * len(locs))[iu]
    print("level %s: %d objects, %d locations, %d pairs" % (args.level, len(objs), len(locs), len(c)))
    print("raw cosine: mean %.3f sd %.3f p10 %.3f p50 %.3f p90 %.3f p99 %.3f" %
          (c.mean(), c.std(), *np.percentile(c, [10, 50, 90, 99])))
    edges = np.percentile(c, np.linspace(0, 100, 11))
    for a, b in zip(edges[:-1], edges[1:]):
        m = (c >= a) & (c <= b)
        print("  cosine [%.2f, %.2f]: %5d pairs, mean lift %.3f" % (a, b, m.sum(), lift[m].mean()))
    print("corr(cosine, lift) = %.3f; mean lift %.3f" % (np.corrcoef(c, lift)[0, 1], lift.mean()))
    for b in (0.0, c.mean(), 0.57):
        s = np.clip(2.0 * (c - b), -0.9, 0.9)
        print("  b = %.2f: share of pairs with sim' > 0: %.2f, mean sim' %.2f" % (b, (s > 0).mean(), s.mean()))


if __name__ == "__main__":
    main()
