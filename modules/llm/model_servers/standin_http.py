"""The stand-in's HTTP handler (standin_server.py): GET /health, GET /v1/models, GET
/v1/models/{id}, POST /v1/chat/completions (standin_request.py); anything else a 404
unknown_url; errors are OpenAI-style replies, logged to stderr."""

import json
import sys
import time

from json_http import JsonHandler
from standin_errors import ApiError
from standin_request import BASE_MODEL, complete, model_quality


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
