"""The HTTP plumbing the project's model servers share (standard library only): a request
handler that answers JSON, HTTP/1.1 with Content-Length, and logs nothing by itself (each
server logs its own requests and errors to stderr)."""
import json
from http.server import BaseHTTPRequestHandler


class JsonHandler(BaseHTTPRequestHandler):
    protocol_version = "HTTP/1.1"

    def log_message(self, fmt, *args):  # quiet; the servers log what matters themselves
        pass

    def _send(self, code, obj):
        body = json.dumps(obj).encode("utf-8")
        self.send_response(code)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(body)))
        self.end_headers()
        self.wfile.write(body)
