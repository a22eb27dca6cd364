"""The stand-in's OpenAI-style error (standin_server.py): an ApiError carries the HTTP status and
the {"error": {...}} reply body; raised by the request checks and the LGBU prompt parser, turned
into the reply by the HTTP handler (standin_http.py)."""


class ApiError(Exception):
    """An OpenAI-style error reply."""

    def __init__(self, status, message, param=None, code=None, etype="invalid_request_error"):
        super().__init__(message)
        self.status, self.message, self.param, self.code, self.etype = (
            status, message, param, code, etype)

    def body(self):
        return {"error": {"message": self.message, "type": self.etype, "param": self.param,
                          "code": self.code}}
