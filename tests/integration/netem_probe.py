#!/usr/bin/python3
"""Measures what a network namespace does to UDP multicast on its loopback: loss, one-way
delay, duplication and reordering, from numbered datagrams (the LCM group and TTL 0, as the
stack uses them). Run inside the namespace (tests/integration/netem_test.sh). Prints one line:
  probe: sent=N received=R loss_pct=L delay_mean_ms=D delay_p1_ms=A delay_p99_ms=B dup_pct=U reorder_pct=O
reorder_pct: the share of first arrivals that overtook a datagram sent before them by the same
sender (a flow: netem reorders only within one, across flows jitter alone reorders).
--senders sockets send in turn, like the stack's publishers (each keeps its order)."""
import argparse
import socket
import struct
import threading
import time

ap = argparse.ArgumentParser()
ap.add_argument("--count", type=int, default=3000)
ap.add_argument("--rate-hz", type=float, default=500.0)
ap.add_argument("--size", type=int, default=200, help="datagram bytes")
ap.add_argument("--senders", type=int, default=10, help="sockets sending in turn (flows, like publishers)")
a = ap.parse_args()
G, P = "239.255.76.67", 7690
rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
rx.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
rx.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 8 << 20)
rx.bind(("", P))
rx.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP,
              struct.pack("4s4s", socket.inet_aton(G), socket.inet_aton("127.0.0.1")))
rx.settimeout(1.5)
got = []


def receive():
    try:
        while True:
            d = rx.recv(70000)
            got.append((time.monotonic(), struct.unpack_from(">Id", d)))
    except socket.timeout:
        pass


t = threading.Thread(target=receive)
t.start()
txs = []
for _ in range(a.senders):
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    tx.setsockopt(socket.IPPROTO_IP, socket.IP_MULTICAST_TTL, 0)
    txs.append(tx)
pad = b"x" * max(0, a.size - 12)
t0 = time.monotonic()
for i in range(a.count):
    while time.monotonic() < t0 + i / a.rate_hz:
        time.sleep(0.0002)
    txs[i % len(txs)].sendto(struct.pack(">Id", i, time.monotonic()) + pad, (G, P))
t.join()
seen, first, delays, dups = set(), [], [], 0
for at, (i, sent) in got:
    if i in seen:
        dups += 1
        continue
    seen.add(i)
    first.append(i)
    delays.append(1e3 * (at - sent))
over, low = 0, {}
for i in reversed(first):
    k = i % a.senders
    if low.get(k, float("inf")) < i:
        over += 1
    low[k] = min(low.get(k, float("inf")), i)
delays.sort()
q = lambda f: delays[min(len(delays) - 1, int(f * (len(delays) - 1)))] if delays else float("nan")
print("probe: sent=%d received=%d loss_pct=%.2f delay_mean_ms=%.2f delay_p1_ms=%.2f delay_p99_ms=%.2f "
      "dup_pct=%.2f reorder_pct=%.2f" % (a.count, len(seen), 100.0 * (a.count - len(seen)) / a.count,
                                         sum(delays) / max(1, len(delays)), q(0.01), q(0.99),
                                         100.0 * dups / max(1, len(seen)), 100.0 * over / max(1, len(first))))
