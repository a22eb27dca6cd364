"""The stand-in's answers (standin_server.py): the prompt kinds (MCQA, LGBU, lettered, other), the
MCQA answer degraded by the quality knob (confusion and tau, deterministic from
sha256(seed, object)), the LGBU answer (the exact Bayes update of the stated belief by the stated
observation, the annotators' h' only into a uniform belief) and the next-token distribution."""

import hashlib
import math
import re

from standin_errors import ApiError
from standin_table import snake

MCQA_RE = re.compile(r"Predict the location of (.+?)\.\s*\n")
LGBU_RE = re.compile(r"^[ \t]*-[ \t]*Current belief about (.+?):[ \t]*(.*?)[ \t\r]*$", re.M)
BELIEF_PAIR_RE = re.compile(r"([^,:]+?)\s*:\s*([0-9]*\.?[0-9]+(?:[eE][-+]?[0-9]+)?)")
NUMBER_RE = re.compile(r"^\+?(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[eE][-+]?[0-9]+)?$")
OPTION_RE = re.compile(r"^\(([A-Z])\) (.*\S)\s*$")
LETTER_MASS = 0.99
FILLERS = (" The", "I", "(")
OFFSET = 1e-3
P_FN = P_FP = 0.01       # the paper's false negative / false positive rates (Sec. III)
MIN_VISIBILITY = 1e-3    # v_eff = max(v, this) in the "found" cases
BELIEF_FLOOR = 1e-3      # belief values below this are raised to it before use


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
