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
"""

import argparse
import hashlib
import ipaddress
import json
import math
import os
import random
import re
import signal
import socket
import sys
import threading
import time
from http.server import ThreadingHTTPServer

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from json_http import JsonHandler  # noqa: E402

BASE_MODEL = "annotator-standin"
MODEL_RE = re.compile(r"^annotator-standin(?:-q([0-9]+(?:\.[0-9]*)?|\.[0-9]+))?$")
MCQA_RE = re.compile(r"Predict the location of (.+?)\.\s*\n")
LGBU_RE = re.compile(r"^[ \t]*-[ \t]*Current belief about (.+?):[ \t]*(.*?)[ \t\r]*$", re.M)
BELIEF_PAIR_RE = re.compile(r"([^,:]+?)\s*:\s*([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)")
NUMBER_RE = re.compile(r"^\+?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?$")
OPTION_RE = re.compile(r"^\(([A-Z])\) (.*\S)\s*$")
MAX_TOP_LOGPROBS = 20  # OpenAI's limit
LETTER_MASS = 0.99
FILLERS = (" The", "I", "(")
OFFSET = 1e-3
P_FN = P_FP = 0.01       # the paper's false negative / false positive rates (Sec. III)
MIN_VISIBILITY = 1e-3    # v_eff = max(v, this) in the "found" cases
BELIEF_FLOOR = 1e-3      # belief values below this are raised to it before use
LOGPROB_FLOOR = 1e-12
ROLES = ("system", "developer", "user", "assistant", "tool", "function")


class ApiError(Exception):
    """An OpenAI-style error reply."""

    def __init__(self, status, message, param=None, code=None, etype="invalid_request_error"):
        super().__init__(message)
        self.status, self.message, self.param, self.code, self.etype = (
            status, message, param, code, etype)

    def body(self):
        return {"error": {"message": self.message, "type": self.etype, "param": self.param,
                          "code": self.code}}


# ------------------------------------------------------------------------------ the table

def snake(text):
    return "_".join(text.strip().lower().split())


def load_table(path):
    """The coco_annotations JSON; raises ValueError naming the file and the problem."""
    try:
        with open(path, "r", encoding="utf-8") as f:
            t = json.load(f)
    except OSError as e:
        raise ValueError("%s: cannot read the annotation table: %s" % (path, e.strerror))
    except (ValueError, UnicodeDecodeError) as e:
        raise ValueError("%s: not JSON: %s" % (path, e))
    objs = t.get("objects") if isinstance(t, dict) else None
    if not isinstance(objs, dict) or not objs:
        raise ValueError("%s: expected {\"objects\": {OBJ: {\"rooms\": ..., "
                         "\"receptacles\": ...}}} with at least one object" % path)
    for o, e in objs.items():
        rooms = e.get("rooms", {}) if isinstance(e, dict) else None
        recs = e.get("receptacles", {}) if isinstance(e, dict) else None
        ok = isinstance(rooms, dict) and isinstance(recs, dict)
        ok = ok and all(isinstance(v, (int, float)) and not isinstance(v, bool)
                        for v in rooms.values())
        ok = ok and all(isinstance(r, dict) and all(
            isinstance(v, (int, float)) and not isinstance(v, bool) for v in r.values())
            for r in recs.values())
        if not ok:
            raise ValueError("%s: object '%s': expected \"rooms\": {ROOM: number} and "
                             "\"receptacles\": {ROOM: {RECEPTACLE: number}}" % (path, o))
    return t


class Annotations:
    def __init__(self, table):
        self.objects = table["objects"]
        self.names = sorted(self.objects)
        rooms = set()
        for e in self.objects.values():
            rooms.update(e.get("rooms", {}))
            rooms.update(e.get("receptacles", {}))
        self.room_types = rooms

    def _mean(self, values):
        values = list(values)
        return sum(values) / len(values) if values else 0.5

    def weights(self, obj, options):
        """h over the parsed options [(kind, room, receptacle)], unnormalised."""
        e = self.objects.get(obj)
        if e is None:
            return [0.5] * len(options)
        rooms = e.get("rooms", {})
        recs = e.get("receptacles", {})
        room_mean = self._mean(rooms.values())
        rec_mean = self._mean(v for r in recs.values() for v in r.values())
        h = []
        for kind, room, rec in options:
            if kind == "room":
                h.append(float(rooms.get(room, room_mean)))
            else:
                h.append(float(recs.get(room, {}).get(rec, rec_mean)))
        return h

    def parse_option(self, text):
        """(kind, room, receptacle) for one option line's text."""
        low = text.strip().lower()
        p = low.rfind(" in ")
        if p > 0:
            room = snake(low[p + 4:])
            if room in self.room_types and low[:p].strip():
                return ("surface", room, snake(low[:p]))
        return ("room", snake(low), None)


# ------------------------------------------------------------------------------ the answer

def unit_hash(*parts):
    """A number in (0, 1) from sha256 of the parts."""
    h = hashlib.sha256("|".join(str(p) for p in parts).encode("utf-8")).digest()
    return (int.from_bytes(h[:8], "big") + 0.5) / 2.0 ** 64


def normalise(v):
    s = sum(v)
    if not s > 0:
        return [1.0 / len(v)] * len(v)
    return [x / s for x in v]


def degrade(ann, obj, quality, seed):
    """(object whose h is used, tau): deterministic from (seed, object)."""
    used = obj
    others = [o for o in ann.names if o != obj]
    if others and unit_hash(seed, obj, "confuse") < 1.0 - quality:
        used = others[min(len(others) - 1, int(unit_hash(seed, obj, "other") * len(others)))]
    u1, u2 = unit_hash(seed, obj, "z1"), unit_hash(seed, obj, "z2")
    z = math.sqrt(-2.0 * math.log(u1)) * math.cos(2.0 * math.pi * u2)  # Box-Muller
    tau = quality * math.exp((1.0 - quality) * z)
    return used, tau


def mcqa_answer(ann, obj, options, quality, seed):
    """d over the options, and (object used, tau, kind) for the log."""
    parsed = [ann.parse_option(o) for o in options]
    used, tau = degrade(ann, obj, quality, seed)
    h = normalise(ann.weights(used, parsed))
    d = normalise([(x + OFFSET) ** tau for x in h])
    kinds = {k for k, _, _ in parsed}
    kind = kinds.pop() if len(kinds) == 1 else "mixed"
    return d, used, tau, kind


def parse_prompt(text):
    """("mcqa", object, [options]) | ("lgbu", object, [options]) | ("lettered", None, [options])
    | ("other", None, [])."""
    options = []
    for line in text.splitlines():
        m = OPTION_RE.match(line.strip())
        if m and ord(m.group(1)) - ord("A") == len(options):
            options.append(m.group(2))
    if not options:
        return "other", None, []
    m = MCQA_RE.search(text)
    if m:
        name = m.group(1).strip()
        words = name.split()
        if len(words) > 1 and words[0].lower() in ("a", "an", "the"):
            words = words[1:]
        return "mcqa", snake(" ".join(words)), options
    lgbu = LGBU_RE.findall(text)
    if lgbu and lgbu[-1][0].strip():  # the last belief line, as parse_lgbu reads it
        return "lgbu", snake(lgbu[-1][0]), options
    return "lettered", None, options


def token_distribution(d):
    """[(token, p)] sorted by p descending (stable: letters in order, then fillers)."""
    letters = [chr(ord("A") + i) for i in range(len(d))]
    fillers = [("The" if f == "I" and "I" in letters else f) for f in FILLERS]
    toks = [(letters[i], LETTER_MASS * d[i]) for i in range(len(d))]
    toks += [(f, (1.0 - LETTER_MASS) / len(fillers)) for f in fillers]
    return sorted(toks, key=lambda t: -t[1])


def entry(token, logprob):
    return {"token": token, "logprob": logprob, "bytes": list(token.encode("utf-8"))}


# ------------------------------------------------------------------------------ the LGBU answer

def option_key(text):
    """An option's text compared case- and underscore-insensitively ("Living room" ==
    "living_room" == "living room")."""
    return " ".join(text.replace("_", " ").lower().split())


def lgbu_field(text, name, param):
    """The value of the (last) context line "- NAME: value"; a 400 naming the field when
    missing."""
    found = re.findall(r"^[ \t]*-[ \t]*%s:[ \t]*(.*?)[ \t\r]*$" % re.escape(name), text, re.M)
    if not found:
        raise ApiError(400, "Invalid LGBU prompt in '%s': the line '- %s: ...' is missing."
                       % (param, name), param, "invalid_value")
    return found[-1]


def parse_lgbu(text, options, param):
    """The observation of an LGBU user message (prompts.cpp LgbuUserPrompt): (belief over the
    options, index of the observed option or None, visibility, found). Malformed fields are a
    400 naming the field (param = the message's content)."""
    belief_text = LGBU_RE.findall(text)[-1][1]
    pairs = {}
    for b in BELIEF_PAIR_RE.finditer(belief_text):
        value = float(b.group(2))
        if math.isfinite(value):
            pairs.setdefault(option_key(b.group(1)), value)
    keys = [option_key(o) for o in options]
    given = [pairs[k] for k in keys if k in pairs]
    if given:
        fill = sum(given) / len(given)
        belief = [pairs.get(k, fill) for k in keys]
    else:
        belief = [1.0] * len(options)
    belief = normalise([max(b, BELIEF_FLOOR) for b in belief])

    location = option_key(lgbu_field(text, "observation_location", param))
    observed = keys.index(location) if location in keys and location != "nowhere" else None

    raw = lgbu_field(text, "visibility", param)
    v = float(raw) if NUMBER_RE.match(raw) else float("nan")
    if not (math.isfinite(v) and 0.0 <= v <= 1.0):
        raise ApiError(400, "Invalid LGBU prompt in '%s': 'visibility' must be a number in "
                       "[0, 1], got '%s'." % (param, raw), param, "invalid_value")

    raw = lgbu_field(text, "result", param)
    result = " ".join(raw.lower().split())
    if result not in ("found", "not found"):
        raise ApiError(400, "Invalid LGBU prompt in '%s': 'result' must be 'found' or "
                       "'not found', got '%s'." % (param, raw), param, "invalid_value")
    return belief, observed, v, result == "found"


def observation_likelihood(n, observed, v, found):
    """P(z | x = option i, v) for the n options, the paper's visibility-aware model (eq. 6)
    with p_fn = p_fp = 0.01; 1 everywhere when the observed location is no option."""
    if observed is None:
        return [1.0] * n
    v_eff = max(v, MIN_VISIBILITY)
    if found:
        at, other = (1.0 - P_FN) * v_eff, P_FP * v_eff
    else:
        at, other = (1.0 - v) + v * P_FN, 1.0 - v * P_FP
    return [at if i == observed else other for i in range(n)]


UNIFORM_TOLERANCE = 0.01  # a uniform belief printed with two decimals (0.33, 0.33, 0.34)


def is_uniform(p, values=None):
    """True if the belief as stated in the prompt (values, before normalisation; p if None)
    is uniform up to its two-decimal rounding; a single option is not (there is nothing to
    add)."""
    v = p if values is None else values
    return len(p) >= 2 and max(v) - min(v) <= UNIFORM_TOLERANCE + 1e-9


def lgbu_answer(ann, obj, options, text, quality, seed, param):
    """d over the options for an LGBU prompt, and a dict for the log.

    d = normalise(lik_i * belief_i * h'_i ** w): the exact Bayes update of the stated belief
    by the stated observation, with the annotators' h' (the MCQA answer for this object and
    these options at this quality: confusion, tau and offset included) only into a uniform
    belief (w = 1; else w = 0: the prior enters once). Q = 0: uniform."""
    belief, observed, v, found = parse_lgbu(text, options, param)
    n = len(options)
    if quality <= 0.0:
        return [1.0 / n] * n, {"w": float("nan"), "used": obj, "tau": 0.0,
                               "observed": observed, "v": v, "found": found}
    lik = observation_likelihood(n, observed, v, found)
    u = 1.0 if is_uniform(belief) else 0.0
    h, used, tau, _ = mcqa_answer(ann, obj, options, quality, seed)
    d = normalise([lik[i] * belief[i] * h[i] ** u for i in range(n)])
    return d, {"w": u, "used": used, "tau": tau, "observed": observed, "v": v, "found": found}


# ------------------------------------------------------------------------------ the request

def message_text(content):
    if content is None:
        return ""
    if isinstance(content, str):
        return content
    if isinstance(content, list):
        out = []
        for part in content:
            if not isinstance(part, dict) or not isinstance(part.get("type"), str):
                raise ApiError(400, "Invalid 'messages': content parts must be objects with "
                               "a 'type'.", "messages")
            if part["type"] == "text":
                if not isinstance(part.get("text"), str):
                    raise ApiError(400, "Invalid 'messages': a text part needs 'text'.",
                                   "messages")
                out.append(part["text"])
        return "\n".join(out)
    raise ApiError(400, "Invalid 'messages': content must be a string or a list of parts.",
                   "messages")


def is_int(v):
    return isinstance(v, int) and not isinstance(v, bool)


def is_num(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def model_quality(name, default_quality):
    if not isinstance(name, str):
        raise ApiError(400, "you must provide a model parameter", "model", None)
    m = MODEL_RE.match(name)
    q = None
    if m:
        q = default_quality if m.group(1) is None else float(m.group(1))
    if q is None or not 0.0 <= q <= 1.0:
        raise ApiError(404, "The model `%s` does not exist or you do not have access to it."
                       % name, None, "model_not_found")
    return q


def validate(req, default_quality):
    """Returns (quality, prompt text of the last user message, whole prompt, parameters)."""
    if not isinstance(req, dict):
        raise ApiError(400, "The request body must be a JSON object.")
    if "model" not in req:
        raise ApiError(400, "you must provide a model parameter", "model", "missing_required_parameter")
    msgs = req.get("messages")
    if not isinstance(msgs, list) or not msgs:
        raise ApiError(400, "Missing required parameter: 'messages'." if msgs is None else
                       "Invalid 'messages': expected a non-empty array of messages.",
                       "messages", "missing_required_parameter" if msgs is None else
                       "invalid_type")
    texts, user, user_index = [], None, len(msgs) - 1
    for i, m in enumerate(msgs):
        if not isinstance(m, dict) or not isinstance(m.get("role"), str):
            raise ApiError(400, "Invalid 'messages[%d]': expected an object with 'role'." % i,
                           "messages[%d]" % i, "invalid_type")
        if m["role"] not in ROLES:
            raise ApiError(400, "Invalid value: '%s'. Supported values are: %s."
                           % (m["role"], ", ".join("'%s'" % r for r in ROLES)),
                           "messages[%d].role" % i, "invalid_value")
        if "content" not in m:
            raise ApiError(400, "Missing required parameter: 'messages[%d].content'." % i,
                           "messages[%d].content" % i, "missing_required_parameter")
        t = message_text(m["content"])
        texts.append(t)
        if m["role"] == "user":
            user, user_index = t, i
    logprobs = req.get("logprobs")
    if logprobs is not None and not isinstance(logprobs, bool):
        raise ApiError(400, "Invalid type for 'logprobs': expected a boolean.", "logprobs",
                       "invalid_type")
    top = req.get("top_logprobs")
    if top is not None:
        if not is_int(top):
            raise ApiError(400, "Invalid type for 'top_logprobs': expected an integer.",
                           "top_logprobs", "invalid_type")
        if top < 0:
            raise ApiError(400, "Invalid 'top_logprobs': integer below minimum value. Expected "
                           "a value >= 0, but got %d instead." % top, "top_logprobs",
                           "integer_below_min_value")
        if top > MAX_TOP_LOGPROBS:
            raise ApiError(400, "Invalid 'top_logprobs': integer above maximum value. Expected "
                           "a value <= %d, but got %d instead." % (MAX_TOP_LOGPROBS, top),
                           "top_logprobs", "integer_above_max_value")
        if logprobs is not True:
            raise ApiError(400, "Invalid value for 'top_logprobs': 'logprobs' must be set to "
                           "true when 'top_logprobs' is used.", "top_logprobs", "invalid_value")
    max_tokens = req.get("max_completion_tokens", req.get("max_tokens"))
    if max_tokens is not None and (not is_int(max_tokens) or max_tokens < 1):
        raise ApiError(400, "Invalid 'max_tokens': expected an integer >= 1.", "max_tokens",
                       "invalid_value")
    temperature = req.get("temperature", 1.0)
    if temperature is None:
        temperature = 1.0
    if not is_num(temperature) or not 0.0 <= temperature <= 2.0:
        raise ApiError(400, "Invalid 'temperature': expected a number between 0 and 2.",
                       "temperature", "invalid_value")
    seed = req.get("seed")
    if seed is not None and not is_int(seed):
        raise ApiError(400, "Invalid type for 'seed': expected an integer.", "seed", "invalid_type")
    n = req.get("n", 1)
    if n is not None and n != 1:
        raise ApiError(400, "The stand-in supports n = 1 only.", "n", "invalid_value")
    if req.get("stream"):
        raise ApiError(400, "The stand-in does not stream (stream must be false).", "stream",
                       "invalid_value")
    quality = model_quality(req["model"], default_quality)  # after the parameter checks
    return quality, (user if user is not None else texts[-1]), "\n".join(texts), {
        "logprobs": logprobs is True, "top": top or 0, "max_tokens": max_tokens,
        "temperature": float(temperature), "seed": seed,
        "prompt_param": "messages[%d].content" % user_index}


def complete(req, ann, default_quality, seed, fingerprint, log):
    quality, user, whole, par = validate(req, default_quality)
    kind, obj, options = parse_prompt(user)
    if kind == "mcqa":
        d, used, tau, okind = mcqa_answer(ann, obj, options, quality, seed)
        dist = token_distribution(d)
    elif kind == "lgbu":
        d, info = lgbu_answer(ann, obj, options, user, quality, seed, par["prompt_param"])
        dist = token_distribution(d)
    elif kind == "lettered":
        dist = token_distribution([1.0 / len(options)] * len(options))
    else:
        dist = [("unknown", 1.0)]
    ranked = [(t, math.log(max(p, LOGPROB_FLOOR))) for t, p in dist]
    if par["temperature"] <= 0.0 or len(ranked) == 1:
        chosen = ranked[0]
    else:
        key = hashlib.sha256(("%s|%s" % (par["seed"], whole)).encode("utf-8")).digest()
        rng = random.Random(int.from_bytes(key[:8], "big"))
        weights = [math.exp(lp / par["temperature"]) for _, lp in ranked]
        chosen = rng.choices(ranked, weights=weights, k=1)[0]
    if log is not None:
        if kind == "mcqa":
            log("object=%s kind=%s quality=%.2f top=%s%s tau=%.3f" % (
                obj, okind, quality, ranked[0][0],
                "" if used == obj else " confused_with=" + used, tau))
        elif kind == "lgbu":
            log("prompt=lgbu object=%s quality=%.2f observed=%s v=%.2f result=%s w=%g top=%s%s"
                " tau=%.3f" % (
                    obj, quality, "none" if info["observed"] is None else
                    chr(ord("A") + info["observed"]), info["v"],
                    "found" if info["found"] else "not_found", info["w"], ranked[0][0],
                    "" if info["used"] == obj else " confused_with=" + info["used"],
                    info["tau"]))
        else:
            log("prompt=%s quality=%.2f top=%s" % (kind, quality, ranked[0][0]))
    logprobs = None
    if par["logprobs"]:
        top = [entry(t, lp) for t, lp in ranked[:min(par["top"], len(ranked))]]
        first = entry(*chosen)
        first["top_logprobs"] = top
        logprobs = {"content": [first], "refusal": None}
    canon = json.dumps(req, sort_keys=True, separators=(",", ":"))
    prompt_tokens = len(whole.split())
    return {
        "id": "chatcmpl-" + hashlib.sha256(canon.encode("utf-8")).hexdigest()[:29],
        "object": "chat.completion",
        "created": int(time.time()),
        "model": req["model"],
        "system_fingerprint": fingerprint,
        "choices": [{
            "index": 0,
            "message": {"role": "assistant", "content": chosen[0], "refusal": None},
            "logprobs": logprobs,
            "finish_reason": "length" if par["max_tokens"] == 1 else "stop",
        }],
        "usage": {"prompt_tokens": prompt_tokens, "completion_tokens": 1,
                  "total_tokens": prompt_tokens + 1},
    }


# ------------------------------------------------------------------------------ the server

def make_handler(ann, quality, seed, fingerprint, verbose):
    def log(msg):
        sys.stderr.write("standin_server: %s\n" % msg)
        sys.stderr.flush()

    models = [BASE_MODEL, "%s-q%.2f" % (BASE_MODEL, quality)]
    created = int(time.time())

    def model_obj(mid):
        return {"id": mid, "object": "model", "created": created, "owned_by": "coco-standin"}

    class Handler(JsonHandler):
        server_version = "coco-standin/1.0"

        def _error(self, e):
            log("HTTP %d %s %s: %s" % (e.status, self.command, self.path, e.message))
            self._send(e.status, e.body())

        def _not_found(self):
            self._error(ApiError(404, "Unknown request URL: %s %s." % (self.command, self.path),
                                 None, "unknown_url"))

        def do_GET(self):
            path = self.path.split("?", 1)[0]
            if path == "/health":
                self._send(200, {"status": "ok"})
            elif path == "/v1/models":
                self._send(200, {"object": "list", "data": [model_obj(m) for m in models]})
            elif path.startswith("/v1/models/"):
                mid = path[len("/v1/models/"):]
                try:
                    model_quality(mid, quality)
                    self._send(200, model_obj(mid))
                except ApiError as e:
                    self._error(e)
            else:
                self._not_found()

        def do_POST(self):
            try:
                length = int(self.headers.get("Content-Length", "0"))
            except ValueError:
                length = -1
            if length < 0:
                self.close_connection = True
                self._error(ApiError(400, "Invalid Content-Length."))
                return
            raw = self.rfile.read(length) if length else b""
            if self.path.split("?", 1)[0] != "/v1/chat/completions":
                self._not_found()
                return
            try:
                try:
                    req = json.loads(raw.decode("utf-8"))
                except (ValueError, UnicodeDecodeError) as e:
                    raise ApiError(400, "We could not parse the JSON body of your request. "
                                   "(%s)" % e)
                self._send(200, complete(req, ann, quality, seed, fingerprint,
                                         log if verbose else None))
            except ApiError as e:
                self._error(e)
            except Exception as e:  # a bug is a 500 with the reason, never a dead server
                self._error(ApiError(500, "internal error: %r" % (e,), None, None, "server_error"))

        def do_PUT(self):
            self._not_found()

        do_DELETE = do_PATCH = do_PUT

    return Handler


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
