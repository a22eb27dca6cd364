"""The soak's `drive`: `LcmLogReader`, which follows lcm-logger's file and keeps the channel
counts and the message timestamps the latencies are measured from."""
import os
import struct
import threading


class LcmLogReader:
    """Follows lcm-logger's file (also across --rotate renames) and keeps what the soak needs:
    per-channel counts, observation/belief times by command id, plan request/plan times by id."""

    SYNC = 0xEDA1DA01

    def __init__(self, path):
        self.path = path
        self.f = None
        self.ino = None
        self.buf = b""
        self.counts = {}
        self.obs = {}      # command_id -> observation utime
        self.belief = {}   # command_id -> first belief utime with that last_command_id
        self.preq = {}     # request_id -> first plan request utime
        self.plan = {}     # request_id -> first plan utime
        self.memory = (0, 0, 0)  # the newest COCO_MEMORY: (utime, entries, bytes)
        self.lock = threading.Lock()

    def _open(self):
        try:
            st = os.stat(self.path)
        except FileNotFoundError:
            return False
        if self.ino != st.st_ino:
            if self.f:
                self._read_all()  # the rest of the rotated file first
                self.f.close()
            self.f = open(self.path, "rb")
            self.ino = st.st_ino
            self.buf = b""
        return True

    def poll(self):
        if self._open():
            self._read_all()

    def _read_all(self):
        while True:
            chunk = self.f.read(1 << 20)
            if not chunk:
                return
            self.buf += chunk
            self._parse()

    def _parse(self):
        b = self.buf
        pos = 0
        n = len(b)
        with self.lock:
            while n - pos >= 28:
                sync, _, _, clen, dlen = struct.unpack_from(">IQQII", b, pos)
                if sync != self.SYNC:  # resynchronise
                    nxt = b.find(b"\xed\xa1\xda\x01", pos + 1)
                    if nxt < 0:
                        pos = n - 3
                        break
                    pos = nxt
                    continue
                if n - pos < 28 + clen + dlen:
                    break
                ch = b[pos + 28:pos + 28 + clen].decode("latin-1")
                d = b[pos + 28 + clen:pos + 28 + clen + dlen]
                self.counts[ch] = self.counts.get(ch, 0) + 1
                try:
                    self._note(ch, d)
                except struct.error:
                    pass  # a flood's truncated copy
                pos += 28 + clen + dlen
        self.buf = b[pos:]

    def _note(self, ch, d):
        # Every message: 8-byte fingerprint, int64 utime first; fingerprints are checked by
        # the channel's first real message (floods send other types too).
        if ch == "COCO_OBSERVATION":
            fp, ut, cid = struct.unpack_from(">qqq", d, 0)
            if self._fp(ch, fp) and cid > 0:
                self.obs.setdefault(cid, ut)
        elif ch == "COCO_BELIEF":
            fp, ut, _seq, slen = struct.unpack_from(">qqqi", d, 0)
            if not self._fp(ch, fp) or slen < 0 or slen > 256:
                return
            (cid,) = struct.unpack_from(">q", d, 28 + slen)
            if cid > 0:
                self.belief.setdefault(cid, ut)
        elif ch == "COCO_MEMORY":  # memory_t: utime, layout (string), entries, bytes
            fp, ut, slen = struct.unpack_from(">qqi", d, 0)
            if not self._fp(ch, fp) or slen < 0 or slen > 4096:
                return
            entries, nbytes = struct.unpack_from(">iq", d, 20 + slen)
            if ut >= self.memory[0]:
                self.memory = (ut, entries, nbytes)
        elif ch in ("COCO_PLAN_REQUEST", "COCO_PLAN"):
            fp, ut, rid = struct.unpack_from(">qqq", d, 0)
            if self._fp(ch, fp) and rid > 0:
                (self.preq if ch == "COCO_PLAN_REQUEST" else self.plan).setdefault(rid, ut)

    _fps = {}

    def _fp(self, ch, fp):
        return self._fps.setdefault(ch, fp) == fp

    def latencies(self, t_from_us, t_to_us):
        """Belief (observation -> belief) and plan (request -> plan) latencies [ms] of the
        messages sent in [t_from_us, t_to_us)."""
        with self.lock:
            b = [(self.belief[c] - u) / 1000.0 for c, u in self.obs.items()
                 if t_from_us <= u < t_to_us and c in self.belief]
            p = [(self.plan[r] - u) / 1000.0 for r, u in self.preq.items()
                 if t_from_us <= u < t_to_us and r in self.plan]
        return b, p
