#!/usr/bin/env python3
"""A bounded soak of planet-server on loopback (~30 s): mixed cold and cached HTTP tile load,
level-of-detail streams with garbage messages and cancels, slow-loris clients, /healthz probes,
and at the end SIGTERM under load. It asserts:

- no 5xx reply except 503 with Retry-After;
- no truncated reply (every body as long as its Content-Length);
- /healthz always answered (200) until SIGTERM;
- the server's peak RSS within the bound docs/api.md gives for its flags (§15, "Memory");
- the server exits 0 after SIGTERM.

Usage: soak.py SERVER_BINARY [--seconds 30]. Exit status 0 when every assertion holds.
"""

import argparse
import base64
import http.client
import json
import os
import random
import signal
import socket
import struct
import subprocess
import sys
import threading
import time

MIB = 1 << 20
FLAGS = {
    "--cache-bytes": 64 * MIB,
    "--threads": 2,
    "--workers": 2,
    "--max-connections": 256,
    "--max-streams": 16,
    "--stream-queue-bytes": 4 * MIB,
    "--header-timeout-ms": 2000,
    "--drain-timeout-ms": 10000,
}


def memory_bound(flags):
    """The bound of docs/api.md §15 ("Memory") for these flags, in bytes."""
    return (flags["--cache-bytes"] + 112 * MIB + 256 * MIB +
            flags["--workers"] * 48 * MIB + flags["--max-connections"] * 64 * 1024 +
            flags["--max-streams"] * flags["--stream-queue-bytes"] + 64 * MIB)


class Failures:
    def __init__(self):
        self.lock = threading.Lock()
        self.items = []
        self.counts = {}

    def fail(self, what):
        with self.lock:
            if len(self.items) < 50:
                self.items.append(what)

    def count(self, what, n=1):
        with self.lock:
            self.counts[what] = self.counts.get(what, 0) + n


def rss_bytes(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    return 0


def check_reply(response, body, failures, where):
    status = response.status
    if status >= 500 and not (status == 503 and response.getheader("Retry-After")):
        failures.fail(f"{where}: {status} without Retry-After" if status == 503 else
                      f"{where}: {status}")
    length = response.getheader("Content-Length")
    if length is not None and response._method != "HEAD" and int(length) != len(body):
        failures.fail(f"{where}: truncated body {len(body)} of {length}")
    failures.count(f"http {status}")


def http_load(port, stop, failures, draining, seed):
    """Keep-alive tile requests: a few hot (cached) tiles and random cold ones."""
    rng = random.Random(seed)
    hot = [f"/v1/planets/0/tiles/{p}.fpt?depth=4" for p in ("L", "T", "C", "R")]
    connection = None
    while not stop.is_set():
        if connection is None:
            connection = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
        if rng.random() < 0.6:
            target = rng.choice(hot)
        else:
            path = "".join(rng.choice("LTCR") for _ in range(rng.randint(1, 8)))
            fmt = rng.choice(("glb", "drc", "fpt"))
            target = (f"/v1/planets/{rng.randint(0, 1000)}/tiles/{path}.{fmt}"
                      f"?depth={rng.randint(2, 5)}")
        try:
            connection.request(rng.choice(("GET", "GET", "HEAD")), target,
                               headers={"Accept-Encoding": rng.choice(("gzip", "identity"))})
            response = connection.getresponse()
            body = response.read()
            check_reply(response, body, failures, target)
            if response.getheader("Connection", "").lower() == "close":
                connection.close()
                connection = None
        except http.client.IncompleteRead as e:
            failures.fail(f"{target}: truncated reply ({e})")
            connection = None
        except (OSError, http.client.HTTPException) as e:
            # A connection closed between requests (reclaimed, timed out, drained) is not a
            # truncated reply: the request was not answered at all, and is retried.
            failures.count(f"http reconnects ({type(e).__name__})")
            if not draining.is_set() and not isinstance(e, (ConnectionError,
                                                            http.client.RemoteDisconnected)):
                failures.fail(f"{target}: {type(e).__name__}: {e}")
            connection = None
            time.sleep(0.05)  # refused while draining: do not spin


def healthz_probe(port, stop, failures, draining):
    """A fresh connection every 100 ms: /healthz must always be answered before SIGTERM."""
    while not stop.is_set():
        try:
            connection = http.client.HTTPConnection("127.0.0.1", port, timeout=5)
            connection.request("GET", "/healthz")
            response = connection.getresponse()
            response.read()
            connection.close()
            if response.status != 200 and not draining.is_set():
                failures.fail(f"/healthz: {response.status}")
            failures.count("healthz answered")
        except (OSError, http.client.HTTPException) as e:
            if not draining.is_set():
                failures.fail(f"/healthz not answered: {type(e).__name__}: {e}")
        time.sleep(0.1)


def ws_frame(opcode, payload):
    mask = os.urandom(4)
    header = bytes([0x80 | opcode])
    n = len(payload)
    if n < 126:
        header += bytes([0x80 | n])
    elif n < 65536:
        header += bytes([0x80 | 126]) + struct.pack("!H", n)
    else:
        header += bytes([0x80 | 127]) + struct.pack("!Q", n)
    return header + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(payload))


def stream_client(port, stop, failures, seed):
    """Streams that want tiles, send garbage and cancels, read a while and go away."""
    rng = random.Random(seed)
    while not stop.is_set():
        try:
            s = socket.create_connection(("127.0.0.1", port), timeout=10)
            key = base64.b64encode(os.urandom(16)).decode()
            s.sendall((f"GET /v1/planets/{rng.randint(0, 3)}/stream HTTP/1.1\r\n"
                       f"Host: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                       f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n").encode())
            head = s.recv(4096)
            status = int(head.split(b" ", 2)[1]) if head.startswith(b"HTTP/1.1 ") else 0
            if status == 101:
                failures.count("streams opened")
                wants = [{"id": i + 1, "path": "".join(rng.choice("LTCR") for _ in range(3)),
                          "depth": rng.randint(1, 4), "format": "fpt", "priority": i}
                         for i in range(rng.randint(1, 20))]
                s.sendall(ws_frame(1, json.dumps({"type": "want", "tiles": wants}).encode()))
                s.sendall(ws_frame(1, rng.choice((b"{not json", b'{"type":"nope"}', b"\xff"))))
                s.sendall(ws_frame(1, json.dumps({"type": "cancel", "ids": [1, 2]}).encode()))
                end = time.time() + rng.uniform(0.2, 1.5)
                while time.time() < end and s.recv(65536):
                    pass
                s.sendall(ws_frame(8, b"\x03\xe8"))
            elif status >= 500 and status != 503:
                failures.fail(f"stream upgrade: {status}")
            s.close()
        except OSError as e:
            failures.count(f"stream errors ({type(e).__name__})")
            time.sleep(0.05)


def slow_loris(port, stop, count):
    """`count` connections that send half a request a byte a second, reconnecting when dropped."""
    sockets = [None] * count
    while not stop.is_set():
        for i in range(count):
            try:
                if sockets[i] is None:
                    sockets[i] = socket.create_connection(("127.0.0.1", port), timeout=1)
                    sockets[i].setblocking(False)
                    sockets[i].send(b"GET /healthz HTTP/1.1\r\nHost: 127.0.0.1\r\nX-Slow: ")
                else:
                    sockets[i].send(b"a")
            except OSError:
                if sockets[i] is not None:
                    sockets[i].close()
                sockets[i] = None
        stop.wait(1.0)
    for s in sockets:
        if s is not None:
            s.close()


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("server")
    parser.add_argument("--seconds", type=float, default=30)
    args = parser.parse_args()

    command = [args.server, "--port", "0", "--log-format", "json", "--log-level", "warn"]
    for flag, value in FLAGS.items():
        command += [flag, str(value)]
    server = subprocess.Popen(command, stdout=subprocess.PIPE, text=True)
    # --log-level warn hides the "listening" line: find the port from /proc instead.
    port = None
    for _ in range(600):
        port = listening_port(server.pid)
        if port:
            break
        time.sleep(0.05)
    if not port:
        server.kill()
        sys.exit("soak: the server did not start listening")

    failures = Failures()
    stop, draining = threading.Event(), threading.Event()
    peak = [0]

    def sample():
        while server.poll() is None:
            peak[0] = max(peak[0], rss_bytes(server.pid))
            time.sleep(0.05)

    threads = [threading.Thread(target=sample)]
    threads += [threading.Thread(target=http_load, args=(port, stop, failures, draining, i))
                for i in range(8)]
    threads += [threading.Thread(target=stream_client, args=(port, stop, failures, 100 + i))
                for i in range(3)]
    threads += [threading.Thread(target=healthz_probe, args=(port, stop, failures, draining)),
                threading.Thread(target=slow_loris, args=(port, stop, 150))]
    for t in threads:
        t.start()
    time.sleep(args.seconds)
    draining.set()  # SIGTERM while the load goes on
    server.send_signal(signal.SIGTERM)
    try:
        code = server.wait(timeout=FLAGS["--drain-timeout-ms"] / 1000 + 20)
    except subprocess.TimeoutExpired:
        server.kill()
        code = "killed: did not exit after SIGTERM"
    stop.set()
    for t in threads:
        t.join()

    bound = memory_bound(FLAGS)
    print(f"soak: {args.seconds:.0f} s; {dict(sorted(failures.counts.items()))}")
    print(f"soak: peak RSS {peak[0] / MIB:.1f} MiB, bound {bound / MIB:.0f} MiB; exit {code}")
    problems = list(failures.items)
    if peak[0] > bound:
        problems.append(f"peak RSS {peak[0]} above the bound {bound}")
    if code != 0:
        problems.append(f"exit status {code}")
    if failures.counts.get("healthz answered", 0) == 0:
        problems.append("no /healthz answered")
    for p in problems:
        print(f"soak: FAIL {p}")
    sys.exit(1 if problems else 0)


def listening_port(pid):
    """The TCP port the process listens on, from /proc/net/tcp and its descriptors."""
    try:
        inodes = set()
        for fd in os.listdir(f"/proc/{pid}/fd"):
            target = os.readlink(f"/proc/{pid}/fd/{fd}")
            if target.startswith("socket:["):
                inodes.add(target[8:-1])
        with open("/proc/net/tcp") as f:
            for line in f.readlines()[1:]:
                fields = line.split()
                if fields[3] == "0A" and fields[9] in inodes:  # LISTEN
                    return int(fields[1].split(":")[1], 16)
    except OSError:
        pass
    return None


if __name__ == "__main__":
    main()
