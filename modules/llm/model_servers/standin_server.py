#!/usr/bin/env python3
"""A stand-in for a hosted model (GPT-4o) that speaks the OpenAI chat-completions protocol.

A REFERENCE, NEVER A DEFAULT. It answers the paper's lettered room/surface question (the MCQA
prior, modules/llm/src/prompts.cpp McqaPrompt) from the Housekeep annotators' placement
weights (a table written by build/bin/coco_annotations), degraded by a quality knob Q in
[0, 1], so the gateway's MCQA path (request, letter logprobs, cyclic orders, floor, cache) can
be exercised through the real protocol when no hosted model can run here. Its answers are the
annotations themselves: any result measured with it is an upper reference for what a model
could give, not a model's result (docs/llm.md, "The stand-in for a hosted model").

    python3 standin_server.py --table annotations.json [--host 127.0.0.1] [--port 18085]
                              [--quality 1.0] [--seed 1] [--verbose]

Standard library only (runs with /usr/bin/python3). Loopback addresses only.

Endpoints: GET /health, GET /v1/models, GET /v1/models/{id}, POST /v1/chat/completions.

Model names: "annotator-standin" (the server's --quality) or "annotator-standin-q<Q>" (e.g.
annotator-standin-q0.50: quality Q for that request). Anything else: 404 model_not_found.

Answers (the last user message):
  - the MCQA prior ("Predict the location of <a/an object>." then "(A) option" lines): h_i =
    the table's weight of the object for option i (room option: objects[o].rooms[room];
    "<receptacle> in <room>": objects[o].receptacles[room][receptacle]); missing entries get the
    mean of the object's known values of that kind (0.5 for an unknown object); h normalised
    over the offered options (all zero: uniform). Degradation, deterministic from
    sha256(seed, object): with probability 1 - Q the object is confused with another table
    object (drawn uniformly) whose h is used; the confidence exponent is
    tau = Q * exp((1 - Q) * z), z ~ N(0, 1); answer d = normalise((h + 1e-3)^tau). Q = 0 gives
    uniform letters, Q = 1 the annotators' distribution.
    Next-token distribution: 0.99 * d on the letters "A", "B", ... and 0.01 spread over three
    filler tokens (" The", "I", "("; "The" instead of "I" when "I" is an option letter), as a
    real model leaks mass; logprob = ln(max(p, 1e-12)).
  - LGBU (prompts.cpp LgbuUserPrompt: "- Current belief about <object>: <belief>", then
    "- observation_location:", "- visibility:", "- result:", "- co_detected:" lines and the
    "(A) option" lines): the exact Bayes update of the stated belief by the stated observation,
    with the annotators' common sense weighted in where the belief is uncertain. Parsed:
      belief_i: the "<option>: <p>" pairs of the belief line, matched to the options by text
        (case, spaces and underscores ignored, so per option, not per letter: any cyclic order
        gets the same per-option answer); an option missing from the belief gets the mean of
        the options' given values, uniform if none parse; floored at 1e-3, normalised;
      observation_location: an option's text, else ("nowhere" or no option) no observation;
      visibility v: a number in [0, 1]; result: "found" | "not found" (either malformed or a
        line missing: 400 invalid_request_error naming the field; co_detected is not used).
    Likelihood (the paper's visibility-aware model, eq. 6, p_fn = p_fp = 0.01,
    v_eff = max(v, 1e-3)): the observed option: found (1 - p_fn) v_eff, not found
    (1 - v) + v p_fn; every other option: found p_fp v_eff, not found 1 - v p_fp; no
    observation: 1 for every option.
    w = 1 if the stated belief is uniform (every value within 0.01 of the others: two-decimal
    rounding of a uniform belief; the belief says nothing yet), else 0.
    Answer d = normalise(lik_i * belief_i * h'_i ** w), h' = the MCQA answer above for the
    same object and options at the same quality (confusion, tau and the 1e-3 offset included,
    deterministic from the same sha256(seed, object)). The annotators' common sense enters
    once, into a belief that holds none yet; a belief that holds anything already holds it
    (an LGBU belief is the previous answer), so later answers are the Bayes update alone.
    (Weighting h' in at every answer counted the annotators again at every look: the belief
    stuck to the surfaces they favour after misses there, and LGBU failed 171 of 300.) Q = 0 gives uniform letters. Emitted
    exactly like the MCQA answer (0.99 d on the letters, 0.01 on the fillers).
    This is still a reference, not a model: the annotators plus exact Bayes arithmetic, an
    upper reference for what a model's LGBU answer could be, not a model's result. (For
    0 < Q < 1 the quality knob degrades only h'; the Bayes arithmetic stays exact.)
  - any other lettered prompt (lines "(A) ..."): uniform letters.
  - anything else: content "unknown", logprob 0.

Code (beside this file, imported from its directory): standin_errors.py (ApiError),
standin_table.py (the table), standin_answer.py (the MCQA and LGBU answers),
standin_request.py (the request checks and the chat.completion reply), standin_http.py (the
HTTP handler); this file: the command line and the server's start, and it re-exports their
names.
"""

import argparse
import hashlib
import ipaddress
import os
import signal
import socket
import sys
import threading
from http.server import ThreadingHTTPServer

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from json_http import JsonHandler  # noqa: E402,F401
# Re-exported: the names this module held before it was split.
from standin_errors import ApiError  # noqa: E402,F401
from standin_table import Annotations, load_table, snake  # noqa: E402,F401
from standin_answer import (  # noqa: E402,F401
    BELIEF_FLOOR, BELIEF_PAIR_RE, FILLERS, LETTER_MASS, LGBU_RE, MCQA_RE, MIN_VISIBILITY,
    NUMBER_RE, OFFSET, OPTION_RE, P_FN, P_FP, UNIFORM_TOLERANCE, degrade, is_uniform,
    lgbu_answer, lgbu_field, mcqa_answer, normalise, observation_likelihood, option_key,
    parse_lgbu, parse_prompt, token_distribution, unit_hash)
from standin_request import (  # noqa: E402,F401
    BASE_MODEL, LOGPROB_FLOOR, MAX_TOP_LOGPROBS, MODEL_RE, ROLES, complete, entry, is_int,
    is_num, message_text, model_quality, validate)
from standin_http import make_handler  # noqa: E402,F401


def loopback(host):
    if host == "localhost":
        return "127.0.0.1"
    try:
        if ipaddress.ip_address(host).is_loopback:
            return host
    except ValueError:
        pass
    return None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--host", default="127.0.0.1", help="a loopback address only")
    ap.add_argument("--port", type=int, default=18085, help="0 = pick a free port")
    ap.add_argument("--table", required=True, help="coco_annotations JSON")
    ap.add_argument("--quality", type=float, default=1.0, help="Q in [0, 1]")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--verbose", action="store_true", help="one stderr line per request")
    args = ap.parse_args(argv)
    host = loopback(args.host)
    if host is None:
        sys.stderr.write("standin_server: refusing to bind %s: loopback addresses only\n"
                         % args.host)
        return 2
    if not 0.0 <= args.quality <= 1.0:
        sys.stderr.write("standin_server: --quality %g is outside [0, 1]\n" % args.quality)
        return 2
    try:
        table = load_table(args.table)
    except ValueError as e:
        sys.stderr.write("standin_server: %s\n" % e)
        return 1
    ann = Annotations(table)
    with open(args.table, "rb") as f:
        fingerprint = "fp_standin_" + hashlib.sha256(f.read()).hexdigest()[:10]

    class Server(ThreadingHTTPServer):
        address_family = socket.AF_INET6 if ":" in host else socket.AF_INET
        daemon_threads = True

    try:
        httpd = Server((host, args.port),
                       make_handler(ann, args.quality, args.seed, fingerprint, args.verbose))
    except OSError as e:
        sys.stderr.write("standin_server: cannot bind %s:%d: %s\n" % (host, args.port, e.strerror))
        return 1

    def stop(signum, frame):
        threading.Thread(target=httpd.shutdown, daemon=True).start()

    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGINT, stop)
    port = httpd.server_address[1]
    sys.stderr.write("standin_server: %d objects from %s, quality %.2f, seed %d (a reference, "
                     "not a model)\n" % (len(ann.names), args.table, args.quality, args.seed))
    sys.stderr.write("standin_server: listening on %s:%d\n" % (host, port))
    sys.stderr.flush()
    httpd.serve_forever()
    httpd.server_close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
