#!/usr/bin/env python3
"""Soak test (issue 15): a steady mix of traffic against one real `quadgrasp serve` for a
long time, sampling the server's resident memory and open descriptors.

Every second it sends RATE requests, drawn in fixed proportions:
  cold meshes   a copy of the shipped bottle with one vertex moved (a new mesh id each):
                import, segmentation, structures and a plan;
  warm plans    by the id of a recent mesh, with a new table height (planned each time);
  scores        a side grasp on a recent mesh;
  bad inputs    malformed JSON (400), a truncated STL (422), an unknown id (404), a wrong
                content type (415);
  slow clients  headers trickled one byte at a time, past --receive-timeout (408);
  oversize      a body announced larger than --max-body-bytes (413).
Each request knows the status it must get; any other status, a socket error or a timeout
is an error. The server runs with --cache-bytes CACHE (default 64 MiB, so eviction is
part of the run). Prints a sample every minute and a summary: RSS at start, after the
warm-up (the first fifth of the run) and at the end, the RSS range after warm-up, the
descriptors at start and end, requests by kind and status, and the errors. Exits 1 on
any error, RSS growth after warm-up beyond 10 %, or more descriptors at the end than at
any time after the warm-up.

  tests/soak/soak.py BIN_DIR SOURCE_DIR [--minutes 30] [--rate 8] [--cache-mib 64]
"""
import argparse
import collections
import http.client
import json
import os
import random
import socket
import struct
import subprocess
import sys
import threading
import time
from concurrent.futures import ThreadPoolExecutor


def rss_kib(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


def descriptors(pid):
    return len(os.listdir(f"/proc/{pid}/fd"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("bin")
    ap.add_argument("source")
    ap.add_argument("--minutes", type=float, default=30)
    ap.add_argument("--rate", type=float, default=8, help="requests per second")
    ap.add_argument("--cache-mib", type=int, default=64)
    a = ap.parse_args()

    log = open("/tmp/quadgrasp-soak-server.log", "wb")
    server = subprocess.Popen(
        [os.path.join(a.bin, "quadgrasp"), "serve", "--listen", "127.0.0.1:0",
         "--cache-bytes", f"{a.cache_mib}MiB", "--receive-timeout", "3", "--max-body-bytes", "8MiB"],
        stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    port = json.loads(server.stderr.readline())["port"]
    threading.Thread(target=lambda: [log.write(l) for l in server.stderr], daemon=True).start()
    pid = server.pid

    bottle = bytearray(open(os.path.join(a.source, "clients", "meshes", "pet_bottle.stl"), "rb").read())
    recent = collections.deque(maxlen=8)  # mesh ids of recent cold meshes
    counts = collections.Counter()
    errors = []
    lock = threading.Lock()
    copy = [0]

    def request(method, path, body=None, ctype="application/json", timeout=60):
        c = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
        data = body if body is None or isinstance(body, (bytes, bytearray)) else json.dumps(body).encode()
        c.request(method, path, body=data, headers={"Content-Type": ctype} if data is not None else {})
        r = c.getresponse()
        raw = r.read()
        c.close()
        return r.status, raw

    def cold():
        with lock:
            copy[0] += 1
            k = copy[0]
        mesh = bytearray(bottle)
        struct.pack_into("<f", mesh, 84 + 12, struct.unpack_from("<f", mesh, 84 + 12)[0] + 1e-7 * k)
        status, raw = request("POST", "/v1/plan?max_grasps=3", bytes(mesh), "model/stl")
        if status == 200:
            with lock:
                recent.append(json.loads(raw)["mesh_id"])
        return status, 200

    def pick():
        with lock:
            return random.choice(recent) if recent else None

    def warm():
        mid = pick()
        if not mid:
            return cold()
        z = -0.001 * random.randint(0, 50)
        status, _ = request("POST", "/v1/plan", {"mesh_id": mid, "max_grasps": 3, "obstacles": [
            {"type": "plane", "point": [0, 0, z], "normal": [0, 0, 1]}]})
        return status, (200, 404)  # 404: evicted meanwhile (the client would send the mesh)

    def score():
        mid = pick()
        if not mid:
            return cold()
        status, _ = request("POST", "/v1/score", {"mesh_id": mid, "grasp": {"pose": {
            "position": [0, 0, 0.09], "orientation": [0.5, 0.5, 0.5, 0.5]}}})
        return status, (200, 404)

    def bad():
        kind = random.randrange(4)
        if kind == 0:
            return request("POST", "/v1/plan", b'{"mesh_id": ')[0], 400
        if kind == 1:
            return request("POST", "/v1/segment", bytes(bottle[:1000]), "model/stl")[0], 422
        if kind == 2:
            return request("POST", "/v1/plan", {"mesh_id": "f" * 64})[0], 404
        return request("POST", "/v1/plan", b"hello", "text/plain")[0], 415

    def slow():
        s = socket.create_connection(("127.0.0.1", port), timeout=20)
        try:
            for ch in b"POST /v1/plan HTTP/1.1\r\nHost: x\r\n":
                s.sendall(bytes([ch]))
                time.sleep(0.15)  # 35 bytes over ~5 s: past --receive-timeout 3
            s.sendall(b"Content-Length: 2\r\n\r\n{}")
            reply = s.recv(4096)
        except OSError:
            reply = b""
        finally:
            s.close()
        # 408, or the connection closed without a word when the server gave up first.
        return (int(reply.split()[1]) if reply.startswith(b"HTTP/1.1") else 408), 408

    def oversize():
        s = socket.create_connection(("127.0.0.1", port), timeout=20)
        try:
            s.sendall(b"POST /v1/segment HTTP/1.1\r\nHost: x\r\nContent-Type: model/stl\r\n"
                      b"Content-Length: 100000000\r\n\r\n" + b"\0" * 65536)
            reply = s.recv(4096)
        except OSError:
            reply = b""
        finally:
            s.close()
        return (int(reply.split()[1]) if reply.startswith(b"HTTP/1.1") else 0), 413

    mix = [(cold, 1), (warm, 10), (score, 4), (bad, 3), (slow, 1), (oversize, 1)]
    kinds = [f for f, w in mix for _ in range(w)]

    def run(fn):
        try:
            status, want = fn()
        except Exception as e:  # a socket error or a timeout
            status, want = f"error: {type(e).__name__}", None
        ok = status == want or (isinstance(want, tuple) and status in want)
        with lock:
            counts[(fn.__name__, status)] += 1
            if not ok:
                errors.append((fn.__name__, status, want))

    start = time.time()
    end = start + 60 * a.minutes
    warmup = start + 12 * a.minutes  # a fifth of the run
    samples = []
    rss0, fds0 = rss_kib(pid), descriptors(pid)
    print(f"soak: server pid {pid} port {port}, {a.minutes} min at {a.rate}/s, --cache-bytes {a.cache_mib} MiB; "
          f"start RSS {rss0 / 1024:.1f} MiB, {fds0} descriptors", flush=True)
    next_sample = start
    with ThreadPoolExecutor(max_workers=32) as pool:
        n = 0
        while time.time() < end:
            n += 1
            target = start + n / a.rate
            time.sleep(max(0, target - time.time()))
            pool.submit(run, random.choice(kinds))
            if time.time() >= next_sample:
                samples.append((time.time() - start, rss_kib(pid), descriptors(pid)))
                t, r, d = samples[-1]
                if len(samples) % 6 == 1:
                    with lock:
                        total = sum(counts.values())
                    print(f"  {t / 60:5.1f} min  RSS {r / 1024:7.1f} MiB  fds {d:4d}  requests {total}"
                          f"  errors {len(errors)}", flush=True)
                next_sample += 10
    time.sleep(6)  # the slow clients' last connections close
    rss1, fds1 = rss_kib(pid), descriptors(pid)
    server.terminate()
    server.wait(timeout=60)

    after = [r for t, r, d in samples if t >= warmup - start]
    at_warm = after[0] if after else rss1
    print(f"soak: RSS start {rss0 / 1024:.1f} MiB, after warm-up {at_warm / 1024:.1f} MiB, end {rss1 / 1024:.1f} MiB;"
          f" after warm-up min {min(after) / 1024:.1f} max {max(after) / 1024:.1f} MiB")
    fds_warm = [d for t, _, d in samples if t >= warmup - start]
    print(f"soak: descriptors start {fds0}, after warm-up {fds_warm[0] if fds_warm else fds1}, end {fds1}"
          f" (max after warm-up {max(fds_warm) if fds_warm else fds1})")
    by_kind = collections.defaultdict(dict)
    for (kind, status), n in sorted(counts.items(), key=str):
        by_kind[kind][str(status)] = n
    print("soak: requests " + json.dumps(by_kind, sort_keys=True))
    print(f"soak: {sum(counts.values())} requests, {len(errors)} errors {errors[:5]}")
    grew = max(after) > 1.10 * at_warm if after else False
    # Descriptors: the import pool's pipes and the connections in flight come and go; what
    # must not happen is more at the end than at any time after the warm-up.
    leaked = fds1 > (max(fds_warm) if fds_warm else fds0)
    bad = errors or grew or leaked or server.returncode != 0
    print("soak: " + ("FAIL" if bad else "PASS") + f" (server exit {server.returncode})")
    sys.exit(1 if bad else 0)


if __name__ == "__main__":
    main()
