#!/usr/bin/env python3
"""Tests of standin_server.py over HTTP on 127.0.0.1 (standard library only).

    /usr/bin/python3 -m unittest discover -s modules/llm/model_servers -p test_standin_server.py -v
"""

import json
import math
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
import unittest
import urllib.error
import urllib.request

HERE = os.path.dirname(os.path.abspath(__file__))
SERVER = os.path.join(HERE, "standin_server.py")

TABLE = {
    "normalisation": "positive",
    "source": "synthetic",
    "objects": {
        "apple": {"rooms": {"kitchen": 0.6, "bathroom": 0.0, "living_room": 0.2},
                  "receptacles": {"kitchen": {"counter": 0.9, "sink": 0.1},
                                  "living_room": {"coffee_table": 0.3}}},
        "toaster": {"rooms": {"kitchen": 0.9, "bathroom": 0.05, "living_room": 0.05},
                    "receptacles": {"kitchen": {"counter": 0.8, "sink": 0.2}}},
        "towel": {"rooms": {"kitchen": 0.1, "bathroom": 0.8, "living_room": 0.1},
                  "receptacles": {"bathroom": {"rack": 0.9}}},
    },
}


def mcqa(obj_with_article, options):
    lines = "".join("(%s) %s\n" % (chr(ord("A") + i), o) for i, o in enumerate(options))
    return ("Predict the location of %s.\n%sReturn the letter that represents the location:"
            % (obj_with_article, lines))


LGBU_SYSTEM = ("You will receive:\n"
               "- Current belief about where an object might be located.\n"
               "- observation_location: the location that was just inspected.\n"
               "- visibility: how much of the location was visible. 0 means not visible at "
               "all, 1 means fully visible.\n"
               "- result: whether the object was found there.\n"
               "- co_detected: other objects found at the same location.\n"
               "Based on this information and common sense, predict where the object is most "
               "likely to be now. Choose the most likely location from the given options.")


def lgbu(obj, belief, location, visibility, result, options, co_detected="none"):
    """The gateway's LGBU user message (prompts.cpp LgbuUserPrompt); visibility is a string
    (the gateway prints "%.2f")."""
    lines = "".join("(%s) %s\n" % (chr(ord("A") + i), o) for i, o in enumerate(options))
    return ("- Current belief about %s: %s\n- observation_location: %s\n- visibility: %s\n"
            "- result: %s\n- co_detected: %s\nGiven this information, where is %s most "
            "likely to be?\n%sReturn the letter that represents the location:"
            % (obj, belief, location, visibility, result, co_detected, obj, lines))


def lgbu_body(model, prompt, **kw):
    """What the gateway's lettered LGBU path sends: the system prompt, then the user prompt."""
    b = body(model, prompt, **kw)
    b["messages"] = [{"role": "system", "content": LGBU_SYSTEM}] + b["messages"]
    return b


def letter_mass(reply, n):
    """The raw probabilities of the letters A.. (not renormalised)."""
    top = reply["choices"][0]["logprobs"]["content"][0]["top_logprobs"]
    lp = {t["token"]: t["logprob"] for t in top}
    return [math.exp(lp.get(chr(ord("A") + i), -math.inf)) for i in range(n)]


def body(model, prompt, **kw):
    b = {"model": model, "messages": [{"role": "user", "content": prompt}], "max_tokens": 1,
         "temperature": 0.0, "logprobs": True, "top_logprobs": 20, "seed": 1}
    b.update(kw)
    return b


def letter_probs(reply, n):
    """Letter probabilities renormalised over the n letters (what the gateway does)."""
    top = reply["choices"][0]["logprobs"]["content"][0]["top_logprobs"]
    lp = {t["token"]: t["logprob"] for t in top}
    p = [math.exp(lp.get(chr(ord("A") + i), -math.inf)) for i in range(n)]
    s = sum(p)
    return [x / s for x in p]


class StandinServer(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.table = os.path.join(cls.tmp.name, "annotations.json")
        with open(cls.table, "w") as f:
            json.dump(TABLE, f)
        cls.proc = subprocess.Popen(
            [sys.executable, SERVER, "--table", cls.table, "--port", "0", "--quality", "1.0"],
            stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True)
        cls.port = None
        deadline = time.time() + 20
        while time.time() < deadline:
            line = cls.proc.stderr.readline()
            if not line:
                break
            m = re.match(r"standin_server: listening on 127\.0\.0\.1:(\d+)$", line.strip())
            if m:
                cls.port = int(m.group(1))
                break
        if cls.port is None:
            cls.proc.kill()
            raise RuntimeError("standin_server did not print its port")
        # Keep reading its stderr (error lines) so the pipe never fills.
        cls.drain = threading.Thread(target=lambda: [None for _ in cls.proc.stderr], daemon=True)
        cls.drain.start()

    @classmethod
    def tearDownClass(cls):
        cls.proc.terminate()
        try:
            cls.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            cls.proc.kill()
            cls.proc.wait()
        cls.drain.join(timeout=10)
        cls.proc.stderr.close()
        cls.tmp.cleanup()

    def request(self, path, payload=None, raw=None):
        url = "http://127.0.0.1:%d%s" % (self.port, path)
        data = raw if raw is not None else (
            None if payload is None else json.dumps(payload).encode())
        req = urllib.request.Request(url, data=data,
                                     headers={"Content-Type": "application/json"})
        try:
            with urllib.request.urlopen(req, timeout=10) as r:
                return r.status, json.loads(r.read())
        except urllib.error.HTTPError as e:
            return e.code, json.loads(e.read())

    def chat(self, payload):
        return self.request("/v1/chat/completions", payload)

    def test_health_and_models(self):
        self.assertEqual(self.request("/health"), (200, {"status": "ok"}))
        code, models = self.request("/v1/models")
        self.assertEqual(code, 200)
        self.assertEqual(models["object"], "list")
        ids = [m["id"] for m in models["data"]]
        self.assertIn("annotator-standin", ids)
        self.assertIn("annotator-standin-q1.00", ids)
        for m in models["data"]:
            self.assertEqual(m["object"], "model")

    def test_reply_schema(self):
        code, r = self.chat(body("annotator-standin",
                                 mcqa("an apple", ["Kitchen", "Living room", "Bathroom"])))
        self.assertEqual(code, 200, r)
        self.assertEqual(r["object"], "chat.completion")
        self.assertTrue(r["id"].startswith("chatcmpl-"))
        self.assertIsInstance(r["created"], int)
        self.assertEqual(r["model"], "annotator-standin")
        self.assertIn("system_fingerprint", r)
        c0 = r["choices"][0]
        self.assertEqual(c0["index"], 0)
        self.assertEqual(c0["message"], {"role": "assistant", "content": "A", "refusal": None})
        self.assertEqual(c0["finish_reason"], "length")
        self.assertIsNone(c0["logprobs"]["refusal"])
        pos = c0["logprobs"]["content"]
        self.assertEqual(len(pos), 1)
        self.assertEqual(pos[0]["token"], "A")
        self.assertEqual(pos[0]["bytes"], [65])
        top = pos[0]["top_logprobs"]
        self.assertEqual(len(top), 6)  # three letters + three fillers (all there are)
        for t in top:
            self.assertEqual(set(t), {"token", "logprob", "bytes"})
            self.assertEqual(t["bytes"], list(t["token"].encode("utf-8")))
            self.assertLessEqual(t["logprob"], 0.0)
        lps = [t["logprob"] for t in top]
        self.assertEqual(lps, sorted(lps, reverse=True))
        self.assertAlmostEqual(sum(math.exp(x) for x in lps), 1.0, places=6)
        letters = sum(math.exp(t["logprob"]) for t in top if t["token"] in "ABC")
        self.assertAlmostEqual(letters, 0.99, places=6)
        u = r["usage"]
        self.assertEqual(u["completion_tokens"], 1)
        self.assertEqual(u["total_tokens"], u["prompt_tokens"] + 1)
        # top_logprobs caps the list; logprobs false gives null.
        _, r2 = self.chat(body("annotator-standin",
                               mcqa("an apple", ["Kitchen", "Living room"]), top_logprobs=2))
        self.assertEqual(len(r2["choices"][0]["logprobs"]["content"][0]["top_logprobs"]), 2)
        b3 = body("annotator-standin", mcqa("an apple", ["Kitchen", "Living room"]),
                  logprobs=False, max_tokens=5)
        del b3["top_logprobs"]
        code, r3 = self.chat(b3)
        self.assertEqual(code, 200, r3)
        self.assertIsNone(r3["choices"][0]["logprobs"])
        self.assertEqual(r3["choices"][0]["finish_reason"], "stop")

    def test_quality_one_is_the_table(self):
        opts = ["Kitchen", "Living room", "Bathroom"]
        _, r = self.chat(body("annotator-standin-q1.00", mcqa("an apple", opts)))
        p = letter_probs(r, 3)
        for got, want in zip(p, [0.75, 0.25, 0.0]):
            self.assertAlmostEqual(got, want, delta=1e-2)
        # Surface options "<receptacle> in <room>", over one room and over two.
        _, r = self.chat(body("annotator-standin", mcqa("an apple",
                                                         ["Sink in kitchen", "Counter in kitchen"])))
        for got, want in zip(letter_probs(r, 2), [0.1, 0.9]):
            self.assertAlmostEqual(got, want, delta=1e-2)
        _, r = self.chat(body("annotator-standin", mcqa(
            "an apple", ["Counter in kitchen", "Coffee table in living room"])))
        for got, want in zip(letter_probs(r, 2), [0.75, 0.25]):
            self.assertAlmostEqual(got, want, delta=1e-2)
        # Unknown option: the mean of the object's known values of that kind.
        _, r = self.chat(body("annotator-standin", mcqa("an apple", ["Kitchen", "Garage"])))
        for got, want in zip(letter_probs(r, 2), [0.6 / (0.6 + 0.8 / 3), 0.8 / 3 / (0.6 + 0.8 / 3)]):
            self.assertAlmostEqual(got, want, delta=1e-2)

    def test_quality_zero_is_uniform(self):
        for obj in ("an apple", "a toaster", "a towel", "a unicorn"):
            _, r = self.chat(body("annotator-standin-q0.00",
                                  mcqa(obj, ["Kitchen", "Living room", "Bathroom"])))
            top = r["choices"][0]["logprobs"]["content"][0]["top_logprobs"]
            lp = [t["logprob"] for t in top if t["token"] in ("A", "B", "C")]
            self.assertEqual(len(lp), 3)
            self.assertAlmostEqual(max(lp) - min(lp), 0.0, places=12)

    def test_deterministic(self):
        b = body("annotator-standin-q0.50", mcqa("a toaster", ["Kitchen", "Bathroom", "Living room"]))
        _, r1 = self.chat(b)
        _, r2 = self.chat(b)
        self.assertEqual(r1["choices"], r2["choices"])
        self.assertEqual(r1["id"], r2["id"])
        # Sampling at temperature 1 is seeded by the request's seed and prompt.
        b = dict(b, temperature=1.0)
        self.assertEqual(self.chat(b)[1]["choices"], self.chat(b)[1]["choices"])

    def test_other_prompts(self):
        lettered = ("Given this information, where is apple most likely to be?\n"
                    "(A) Kitchen\n(B) Bathroom\nReturn the letter that represents the location:")
        _, r = self.chat(body("annotator-standin", lettered))
        p = letter_probs(r, 2)
        self.assertAlmostEqual(p[0], p[1], places=12)
        _, r = self.chat(body("annotator-standin", "Explain the common use of a toaster."))
        c = r["choices"][0]
        self.assertEqual(c["message"]["content"], "unknown")
        self.assertEqual(c["logprobs"]["content"][0]["top_logprobs"],
                         [{"token": "unknown", "logprob": 0.0, "bytes": list(b"unknown")}])

    # ---------------------------------------------------------------- LGBU

    def lgbu_probs(self, model, prompt, n):
        code, r = self.chat(lgbu_body(model, prompt))
        self.assertEqual(code, 200, r)
        return letter_probs(r, n)

    def test_lgbu_worked_example(self):
        # Apple, two rooms, quality 1 (tau = 1, never confused), seed irrelevant at Q = 1.
        #   h  (TABLE: kitchen 0.6, living_room 0.2) = [0.75, 0.25];
        #   h' = normalise(h + 0.001) = [0.751, 0.251] / 1.002.
        #   Likelihood, v = 0.8, not found, p_fn = p_fp = 0.01:
        #     kitchen (observed):  (1 - 0.8) + 0.8 * 0.01 = 0.208
        #     living room:         1 - 0.8 * 0.01        = 0.992
        #   belief [0.5, 0.5]: u = ln 2 / ln 2 = 1, so h'^u = h'.
        #   d proportional to [0.208 * 0.5 * 0.751, 0.992 * 0.5 * 0.251] / 1.002
        #     proportional to [0.156208, 0.248992] (sum 0.4052)
        #     = [0.385508391, 0.614491609]
        #   Letters carry 0.99 of the mass: A = 0.381653307, B = 0.608346693.
        prompt = lgbu("apple", "kitchen: 0.50, living room: 0.50", "kitchen", "0.80",
                      "not found", ["Kitchen", "Living room"], "banana, mug")
        code, r = self.chat(lgbu_body("annotator-standin-q1.00", prompt))
        self.assertEqual(code, 200, r)
        got = letter_mass(r, 2)
        self.assertAlmostEqual(got[0], 0.99 * 0.156208 / 0.4052, delta=1e-6)
        self.assertAlmostEqual(got[1], 0.99 * 0.248992 / 0.4052, delta=1e-6)
        self.assertAlmostEqual(got[0], 0.381653307, delta=1e-6)
        self.assertAlmostEqual(got[1], 0.608346693, delta=1e-6)
        self.assertEqual(r["choices"][0]["message"]["content"], "B")
        # The same schema as the MCQA answer: 2 letters + 3 fillers, total mass 1.
        top = r["choices"][0]["logprobs"]["content"][0]["top_logprobs"]
        self.assertEqual(len(top), 5)
        self.assertAlmostEqual(sum(math.exp(t["logprob"]) for t in top), 1.0, places=9)

    def test_lgbu_found_at_the_inspected_surface(self):
        # The kitchen's surfaces (the table is not in TABLE: the mean of the apple's
        # receptacle weights, 0.433); found on the table, the annotators' second choice.
        opts = ["Counter in kitchen", "Sink in kitchen", "Table in kitchen"]
        belief = "counter in kitchen: 0.33, sink in kitchen: 0.33, table in kitchen: 0.33"
        for vis in ("0.73", "0.05", "0.00"):  # v = 0: v_eff = 0.001, the same ratio 99
            p = self.lgbu_probs("annotator-standin", lgbu(
                "apple", belief, "table in kitchen", vis, "found", opts), 3)
            self.assertGreaterEqual(p[2], 0.95, vis)
        # Found on the sink, which both the belief (0.30) and the annotators (0.1) disfavour:
        # the likelihood ratio of a detection is (1 - p_fn) / p_fp = 99, so the answer is the
        # sink. The belief is not uniform, so it already holds whatever common sense it was
        # given (w = 0): the Bayes update alone,
        #   sink / counter = (0.99 * 0.73 * 0.3) / (0.01 * 0.73 * 0.7) = 42.428571
        #   p(sink) = 42.428571 / 43.428571 = 0.976974
        # (with the annotators weighed in again, (0.101 / 0.901) ** w, it would be 0.86050 at
        # the belief's entropy as w, or 0.82630 at w = 1.)
        prompt = lgbu("apple", "counter in kitchen: 0.70, sink in kitchen: 0.30",
                      "sink in kitchen", "0.73", "found", opts[:2])
        p = self.lgbu_probs("annotator-standin", prompt, 2)
        self.assertAlmostEqual(p[1], 0.976974, delta=1e-5)

    def test_lgbu_common_sense_enters_once(self):
        # An LGBU belief is the previous answer. Two misses in a row in the kitchen, which the
        # annotators favour for the apple (h' = [0.751, 0.251] / 1.002), at v = 0.8:
        # the first answer (uniform belief, w = 1) is the worked example's [0.385508, 0.614492];
        # the second, told that belief (two decimals: 0.39 / 0.61, not uniform, w = 0), is
        # the Bayes update alone: [0.39 * 0.208, 0.61 * 0.992] = [0.08112, 0.60512]
        #   -> kitchen 0.118209. Weighing the annotators in again would give 0.286 (w = 1).
        opts = ["Kitchen", "Living room"]
        first = self.lgbu_probs("annotator-standin", lgbu(
            "apple", "kitchen: 0.50, living room: 0.50", "kitchen", "0.80", "not found", opts), 2)
        self.assertAlmostEqual(first[0], 0.385508, delta=1e-5)
        belief = "kitchen: %.2f, living room: %.2f" % (first[0], first[1])
        self.assertEqual(belief, "kitchen: 0.39, living room: 0.61")
        second = self.lgbu_probs("annotator-standin", lgbu(
            "apple", belief, "kitchen", "0.80", "not found", opts), 2)
        self.assertAlmostEqual(second[0], 0.08112 / (0.08112 + 0.60512), delta=1e-5)
        self.assertAlmostEqual(second[0], 0.118209, delta=1e-5)
        # A uniform belief printed with rounding (0.33 / 0.33 / 0.34) still takes the
        # annotators in: with no observation it is the MCQA answer.
        opts3 = ["Kitchen", "Living room", "Bathroom"]
        p = self.lgbu_probs("annotator-standin", lgbu(
            "apple", "kitchen: 0.33, living room: 0.33, bathroom: 0.34", "nowhere", "0.00",
            "not found", opts3), 3)
        _, r = self.chat(body("annotator-standin", mcqa("an apple", opts3)))
        for got, want in zip(p, letter_probs(r, 3)):
            self.assertAlmostEqual(got, want, delta=2e-3)

    def test_lgbu_peaked_belief_follows_bayes_not_the_annotators(self):
        # The belief is sure of the bathroom, which the annotators rule out for an apple
        # (weight 0); a miss in the kitchen (v = 0.5) does not change that.
        opts = ["Kitchen", "Living room", "Bathroom"]
        belief = [0.01, 0.01, 0.98]
        prompt = lgbu("apple", "kitchen: 0.01, living room: 0.01, bathroom: 0.98", "kitchen",
                      "0.50", "not found", opts)
        p = self.lgbu_probs("annotator-standin", prompt, 3)
        lik = [(1 - 0.5) + 0.5 * 0.01, 1 - 0.5 * 0.01, 1 - 0.5 * 0.01]
        bayes = [l * b for l, b in zip(lik, belief)]
        bayes = [x / sum(bayes) for x in bayes]
        u = -sum(b * math.log(b) for b in belief) / math.log(3)
        self.assertLess(u, 0.11)
        self.assertEqual(p.index(max(p)), 2)
        self.assertGreater(p[2], 0.95)
        for got, want in zip(p, bayes):
            self.assertAlmostEqual(got, want, delta=0.02)
        # The annotators alone (MCQA) put the bathroom near 0.
        _, r = self.chat(body("annotator-standin", mcqa("an apple", opts)))
        self.assertLess(letter_probs(r, 3)[2], 0.01)

    def test_lgbu_no_observation_is_the_mcqa_answer(self):
        # Uniform belief (u = 1; the bathroom is missing from the belief and gets the mean of
        # the given values) and no observation ("nowhere", likelihood 1): d = h', the MCQA
        # answer for the same object and options, at every quality (confusion and tau too).
        opts = ["Kitchen", "Living room", "Bathroom"]
        prompt = lgbu("toaster", "kitchen: 0.33, living room: 0.33", "nowhere", "0.00",
                      "not found", opts)
        for model in ("annotator-standin", "annotator-standin-q0.50", "annotator-standin-q0.20"):
            p = self.lgbu_probs(model, prompt, 3)
            _, r = self.chat(body(model, mcqa("a toaster", opts)))
            for got, want in zip(p, letter_probs(r, 3)):
                self.assertAlmostEqual(got, want, delta=1e-9, msg=model)
        # An observed location that is no option is no observation either.
        p = self.lgbu_probs("annotator-standin", lgbu(
            "toaster", "kitchen: 0.33, living room: 0.33, bathroom: 0.33", "garage", "0.90",
            "not found", opts), 3)
        _, r = self.chat(body("annotator-standin", mcqa("a toaster", opts)))
        for got, want in zip(p, letter_probs(r, 3)):
            self.assertAlmostEqual(got, want, delta=1e-9)

    def test_lgbu_quality_zero_is_uniform(self):
        for result in ("found", "not found"):
            prompt = lgbu("apple", "kitchen: 0.10, living room: 0.20, bathroom: 0.70",
                          "bathroom", "0.90", result, ["Kitchen", "Living room", "Bathroom"])
            code, r = self.chat(lgbu_body("annotator-standin-q0.00", prompt))
            self.assertEqual(code, 200, r)
            got = letter_mass(r, 3)
            for x in got:
                self.assertAlmostEqual(x, 0.99 / 3, places=12)

    def test_lgbu_option_order_invariance(self):
        opts = ["Kitchen", "Living room", "Bathroom"]
        belief = "kitchen: 0.20, living room: 0.50, bathroom: 0.30"
        for model in ("annotator-standin", "annotator-standin-q0.50"):
            for loc, vis, res in (("living room", "0.60", "not found"),
                                  ("bathroom", "0.40", "found")):
                per_option = None
                for k in range(3):
                    shown = opts[k:] + opts[:k]
                    p = self.lgbu_probs(model, lgbu("apple", belief, loc, vis, res, shown), 3)
                    this = {o: x for o, x in zip(shown, p)}
                    if per_option is None:
                        per_option = this
                    for o in opts:
                        self.assertAlmostEqual(this[o], per_option[o], delta=1e-9,
                                               msg="%s %s order %d" % (model, o, k))

    def test_lgbu_malformed(self):
        opts = ["Kitchen", "Living room"]
        good = dict(obj="apple", belief="kitchen: 0.50, living room: 0.50", location="kitchen",
                    visibility="0.80", result="not found", options=opts)
        for field, value in (("visibility", "abc"), ("visibility", "1.50"),
                             ("visibility", "nan"), ("result", "maybe")):
            prompt = lgbu(**dict(good, **{field: value}))
            code, r = self.chat(lgbu_body("annotator-standin", prompt))
            self.assertEqual(code, 400, (field, value, r))
            self.assertEqual(set(r["error"]), {"message", "type", "param", "code"})
            self.assertEqual(r["error"]["type"], "invalid_request_error")
            self.assertEqual(r["error"]["param"], "messages[1].content")
            self.assertIn("'%s'" % field, r["error"]["message"])
            self.assertIn(value, r["error"]["message"])
        # A missing line names the field too.
        prompt = lgbu(**good).replace("- visibility: 0.80\n", "")
        code, r = self.chat(lgbu_body("annotator-standin", prompt))
        self.assertEqual(code, 400, r)
        self.assertIn("visibility", r["error"]["message"])
        # The server is still up and answers the good prompt.
        self.assertEqual(self.request("/health"), (200, {"status": "ok"}))
        code, _ = self.chat(lgbu_body("annotator-standin", lgbu(**good)))
        self.assertEqual(code, 200)

    def test_validation(self):
        prompt = mcqa("an apple", ["Kitchen", "Bathroom"])
        code, r = self.chat(body("annotator-standin", prompt, top_logprobs=21))
        self.assertEqual(code, 400)
        self.assertEqual(r["error"]["param"], "top_logprobs")
        self.assertEqual(r["error"]["type"], "invalid_request_error")
        self.assertEqual(set(r["error"]), {"message", "type", "param", "code"})
        code, r = self.chat(body("annotator-standin", prompt, top_logprobs=5, logprobs=False))
        self.assertEqual((code, r["error"]["param"]), (400, "top_logprobs"))
        code, r = self.chat(body("annotator-standin", prompt, top_logprobs="5"))
        self.assertEqual(code, 400)
        b = body("annotator-standin", prompt)
        del b["messages"]
        code, r = self.chat(b)
        self.assertEqual((code, r["error"]["param"]), (400, "messages"))
        code, r = self.chat(dict(b, messages=[{"content": "hi"}]))
        self.assertEqual(code, 400)
        code, r = self.request("/v1/chat/completions", raw=b'{"model": ')
        self.assertEqual(code, 400)
        self.assertIn("error", r)
        for model in ("gpt-4o", "annotator-standin-q1.5", "annotator-standin-qx"):
            code, r = self.chat(body(model, prompt))
            self.assertEqual(code, 404, model)
            self.assertEqual(r["error"]["code"], "model_not_found")
        code, r = self.request("/v1/completions", {"model": "annotator-standin", "prompt": "x"})
        self.assertEqual(code, 404)
        self.assertEqual(set(r["error"]), {"message", "type", "param", "code"})
        code, _ = self.request("/nothing")
        self.assertEqual(code, 404)


class StandinCommandLine(unittest.TestCase):
    def test_non_loopback_host_is_refused(self):
        with tempfile.TemporaryDirectory() as d:
            table = os.path.join(d, "t.json")
            with open(table, "w") as f:
                json.dump(TABLE, f)
            for host in ("0.0.0.0", "192.168.1.10", "example.com"):
                p = subprocess.run([sys.executable, SERVER, "--table", table, "--port", "0",
                                    "--host", host], capture_output=True, text=True, timeout=20)
                self.assertNotEqual(p.returncode, 0, host)
                self.assertIn("loopback", p.stderr)

    def test_bad_table_names_the_file(self):
        with tempfile.TemporaryDirectory() as d:
            table = os.path.join(d, "broken.json")
            with open(table, "w") as f:
                f.write("{not json")
            p = subprocess.run([sys.executable, SERVER, "--table", table, "--port", "0"],
                               capture_output=True, text=True, timeout=20)
            self.assertEqual(p.returncode, 1)
            self.assertIn(table, p.stderr)


if __name__ == "__main__":
    unittest.main()
