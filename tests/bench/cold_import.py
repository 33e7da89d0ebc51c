#!/usr/bin/env python3
"""Cold import latency of running `quadgrasp serve`s, compared side by side.

Each request is a POST /v1/segment (with --plan: /v1/plan, the whole cold path: import,
segmentation, planning structures, plan) of MESH (a binary STL) as a source the server
has not seen: its 80-byte header is changed each time, and the mesh is deleted after, so
every request imports (and segments). The servers get one request each in turn, so
that all of them see the same machine load; PAUSE seconds between requests let a
server's background work (its import pool's replacement worker, the planning
structures) end first. Prints, per server, timing_ms.import and timing_ms.total
(quartiles) and the wall time seen by this client. Run it by hand; the figures go to
the README with the machine they ran on.

  tests/bench/cold_import.py [--plan] MESH REQUESTS PAUSE PORT [PORT ...]
  e.g. tests/bench/cold_import.py clients/meshes/pet_bottle.stl 20 0.7 8080 8081
"""
import json
import statistics
import sys
import time
import urllib.request


def quartiles(xs):
    xs = sorted(xs)
    k = len(xs)
    return "p25 %.1f median %.1f p75 %.1f" % (xs[k // 4], statistics.median(xs), xs[(3 * k) // 4])


def main():
    args = sys.argv[1:]
    endpoint = "segment"
    if args and args[0] == "--plan":
        endpoint, args = "plan", args[1:]
    if len(args) < 4:
        sys.exit(__doc__)
    path, n, pause = args[0], int(args[1]), float(args[2])
    ports = [int(p) for p in args[3:]]
    base = open(path, "rb").read()
    rows = {p: [] for p in ports}
    for i in range(n):
        for port in ports:
            head = ("cold_import %d %d %f" % (i, port, time.time())).encode().ljust(80, b" ")
            req = urllib.request.Request("http://127.0.0.1:%d/v1/%s" % (port, endpoint),
                                         data=head + base[80:],
                                         headers={"Content-Type": "model/stl"})
            t = time.perf_counter()
            answer = json.load(urllib.request.urlopen(req))
            wall_ms = 1e3 * (time.perf_counter() - t)
            timing = answer["timing_ms"]
            rows[port].append((timing["import"], timing["total"], wall_ms, timing["segment"],
                               timing.get("plan", 0)))
            urllib.request.urlopen(urllib.request.Request(
                "http://127.0.0.1:%d/v1/meshes/%s" % (port, answer["mesh_id"]),
                method="DELETE")).read()
            time.sleep(pause)
    for port in ports:
        r = rows[port]
        print("%s, port %d, /v1/%s: import ms %s | segment ms median %.1f%s | total ms %s | "
              "wall ms median %.1f" % (
                  path.rsplit("/", 1)[-1], port, endpoint, quartiles([x[0] for x in r]),
                  statistics.median([x[3] for x in r]),
                  " | plan ms median %.1f" % statistics.median([x[4] for x in r])
                  if endpoint == "plan" else "",
                  quartiles([x[1] for x in r]), statistics.median([x[2] for x in r])))


if __name__ == "__main__":
    main()
