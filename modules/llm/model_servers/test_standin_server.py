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
