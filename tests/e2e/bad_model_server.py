#!/usr/bin/env python3
"""A misbehaving OpenAI-protocol HTTP server for tests/e2e/model_fault_test.sh.

Speaks real HTTP/1.1 (http.server) on 127.0.0.1 only, one thread per connection, and
answers every POST (/v1/completions, /v1/chat/completions, /v1/embeddings) badly:

  --mode slow     accepts, reads the request, sleeps --delay-s (longer than the gateway's
                  llm.request_timeout_s), then sends a well-formed reply nobody waits for
  --mode garbage  HTTP 200 at once: a non-JSON body for completions, JSON of the wrong shape
                  for embeddings ({"object": "list", "data": "not a list"})

GET /health answers 200 {"status": "ok"} in both modes, so only the model calls fail.
Prints "bad_model_server: ready ..." once listening (the launch file's readiness line) and
one line per request. Debian's /usr/bin/python3 only, no packages.
"""
import argparse
import json
import sys
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--mode", choices=["slow", "garbage"], required=True)
    ap.add_argument("--port", type=int, required=True)
    ap.add_argument("--delay-s", type=float, default=3.0, help="slow: seconds before answering")
    args = ap.parse_args()

    def good_reply(path):
        if path.endswith("/embeddings"):
            return {"object": "list", "data": [{"object": "embedding", "index": 0,
                                                "embedding": [0.1] * 384}]}
        top = [{"id": 1, "token": " kitchen", "bytes": [], "logprob": -1.0}]
        return {"object": "text_completion",
                "choices": [{"index": 0, "text": " kitchen", "finish_reason": "length",
                             "logprobs": {"content": [{"id": 1, "token": " kitchen",
                                                       "logprob": -1.0, "top_logprobs": top}]}}]}

    class Handler(BaseHTTPRequestHandler):
        protocol_version = "HTTP/1.1"

        def log_message(self, fmt, *a):  # one line per request on stdout instead
            pass

        def send(self, code, body, ctype="application/json"):
            data = body.encode() if isinstance(body, str) else body
            try:
                self.send_response(code)
                self.send_header("Content-Type", ctype)
                self.send_header("Content-Length", str(len(data)))
                self.send_header("Connection", "close")
                self.end_headers()
                self.wfile.write(data)
            except (BrokenPipeError, ConnectionResetError):
                print(f"bad_model_server: {self.path}: client gone before the reply", flush=True)
            self.close_connection = True

        def do_GET(self):
            if self.path.rstrip("/").endswith("/health"):
                self.send(200, '{"status": "ok"}')
            else:
                self.send(404, '{"error": {"message": "not found"}}')

        def do_POST(self):
            n = int(self.headers.get("Content-Length") or 0)
            self.rfile.read(n)
            if args.mode == "slow":
                print(f"bad_model_server: POST {self.path}: answering in {args.delay_s:g} s",
                      flush=True)
                time.sleep(args.delay_s)
                self.send(200, json.dumps(good_reply(self.path)))
            elif self.path.endswith("/embeddings"):
                print(f"bad_model_server: POST {self.path}: 200 with wrong-shape JSON", flush=True)
                self.send(200, '{"object": "list", "data": "not a list"}')
            else:
                print(f"bad_model_server: POST {self.path}: 200 with a non-JSON body", flush=True)
                self.send(200, "<html><body>502 Bad Gateway (not JSON)</body></html>",
                          "text/html")

    ThreadingHTTPServer.daemon_threads = True
    ThreadingHTTPServer.allow_reuse_address = True
    srv = ThreadingHTTPServer(("127.0.0.1", args.port), Handler)
    print(f"bad_model_server: ready, mode {args.mode}, http://127.0.0.1:{args.port}/v1",
          flush=True)
    try:
        srv.serve_forever()
    except KeyboardInterrupt:
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
