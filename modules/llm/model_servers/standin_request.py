"""The stand-in's OpenAI chat-completions request and reply (standin_server.py): the model names
(annotator-standin, annotator-standin-q<Q>), the request checks (OpenAI's error messages), and
complete(), which answers one request (standin_answer.py) as a chat.completion with logprobs."""

import hashlib
import json
import math
import random
import re
import time

from standin_answer import lgbu_answer, mcqa_answer, parse_prompt, token_distribution
from standin_errors import ApiError

BASE_MODEL = "annotator-standin"
MODEL_RE = re.compile(r"^annotator-standin(?:-q([0-9]+(?:\.[0-9]*)?|\.[0-9]+))?$")
MAX_TOP_LOGPROBS = 20  # OpenAI's limit
LOGPROB_FLOOR = 1e-12
ROLES = ("system", "developer", "user", "assistant", "tool", "function")


def entry(token, logprob):
    return {"token": token, "logprob": logprob, "bytes": list(token.encode("utf-8"))}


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
