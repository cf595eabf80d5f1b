#!/usr/bin/env python3
"""N concurrent requests for one URL: opens N connections first, then sends the same GET on all
of them as fast as it can, and reads every response to the end (Connection: close).

    burst.py HOST PORT TARGET [N] [METHOD]

METHOD is GET (default) or HEAD. Prints one JSON line: n, ok (status 200 with the full body; for
HEAD, status 200), distinct bodies (sha256; for HEAD, distinct ETags), statuses,
send_ms (first to last request sent), wall_ms (first request sent to last response read),
bytes. Loopback only; bounded by N and a 60 s timeout.
"""
import hashlib
import json
import selectors
import socket
import sys
import time


def main():
    host, port, target = sys.argv[1], int(sys.argv[2]), sys.argv[3]
    n = int(sys.argv[4]) if len(sys.argv) > 4 else 1000
    method = sys.argv[5] if len(sys.argv) > 5 else "GET"
    if method not in ("GET", "HEAD"):
        sys.exit("burst.py: GET or HEAD")
    if host not in ("127.0.0.1", "localhost", "::1"):
        sys.exit("burst.py: loopback only")
    request = (f"{method} {target} HTTP/1.1\r\nHost: {host}:{port}\r\n"
               "Connection: close\r\n\r\n").encode()
    socks = []
    for _ in range(n):
        s = socket.create_connection((host, port), timeout=30)
        s.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        socks.append(s)
    time.sleep(0.2)  # let the server accept them all before the first request
    sel = selectors.DefaultSelector()
    buffers = {}
    t0 = time.perf_counter()
    for s in socks:
        s.sendall(request)
    t_sent = time.perf_counter()
    for s in socks:
        s.setblocking(False)
        sel.register(s, selectors.EVENT_READ)
        buffers[s] = bytearray()
    open_count = n
    deadline = time.monotonic() + 60
    while open_count and time.monotonic() < deadline:
        for key, _ in sel.select(timeout=1):
            s = key.fileobj
            try:
                chunk = s.recv(1 << 20)
            except BlockingIOError:
                continue
            except ConnectionError:
                chunk = b""
            if chunk:
                buffers[s] += chunk
            else:
                sel.unregister(s)
                s.close()
                open_count -= 1
    t_done = time.perf_counter()
    statuses, digests, ok, total = {}, set(), 0, 0
    for data in buffers.values():
        head, _, body = bytes(data).partition(b"\r\n\r\n")
        lines = head.split(b"\r\n")
        status = lines[0].split(b" ")[1].decode() if lines and b" " in lines[0] else "none"
        statuses[status] = statuses.get(status, 0) + 1
        length, etag = None, None
        for line in lines[1:]:
            name, _, value = line.partition(b":")
            if name.strip().lower() == b"content-length":
                length = int(value.strip())
            if name.strip().lower() == b"etag":
                etag = value.strip().decode()
        total += len(data)
        if status == "200" and method == "HEAD" and not body:
            ok += 1
            digests.add(etag)
        elif status == "200" and length == len(body):
            ok += 1
            digests.add(hashlib.sha256(body).hexdigest())
    print(json.dumps({"n": n, "ok": ok, "distinct_bodies": len(digests), "statuses": statuses,
                      "unfinished": open_count, "send_ms": round((t_sent - t0) * 1000, 1),
                      "wall_ms": round((t_done - t0) * 1000, 1), "bytes": total}))


if __name__ == "__main__":
    main()
