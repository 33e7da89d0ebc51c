#!/usr/bin/env python3
"""What the mesh cache's two tiers cost and save, against a running `quadgrasp serve`.

Sends COUNT new copies of MESH (a binary STL; copy k moved k·10 µm along x by a change of
every vertex, so each is a new mesh), each segmented and planned once, then reports:
the cache's own byte count (quadgrasp_cache_bytes), whole and shelved entries, and the
server's resident memory (VmRSS of PID) before and after; the bytes per face of one
whole and one shelved entry (GET /v1/meshes/{id}); and a plan on the oldest shelved id
(the planning structures rebuilt, no import or segmentation) against a cold plan of a
new copy. Run it by hand; the figures go to the README with the machine they ran on.

  tests/bench/cache_tiers.py MESH COUNT PORT PID
"""
import json
import re
import struct
import sys
import time
import urllib.request


def rss_mib(pid):
    with open("/proc/%d/status" % pid) as f:
        return int(re.search(r"VmRSS:\s+(\d+)", f.read()).group(1)) / 1024


def moved(stl, k):
    n = struct.unpack_from("<I", stl, 80)[0]
    out = bytearray(stl)
    for i in range(n):
        base = 84 + 50 * i
        for v in range(3):
            off = base + 12 + 12 * v
            x = struct.unpack_from("<f", out, off)[0]
            struct.pack_into("<f", out, off, x + 1e-5 * k)
    return bytes(out)


def call(port, path, body=None, ctype="application/json"):
    req = urllib.request.Request("http://127.0.0.1:%d%s" % (port, path), data=body,
                                 headers={"Content-Type": ctype} if body else {})
    t = time.perf_counter()
    with urllib.request.urlopen(req) as r:
        return json.load(r), 1e3 * (time.perf_counter() - t)


def metric(port, name):
    with urllib.request.urlopen("http://127.0.0.1:%d/metrics" % port) as r:
        text = r.read().decode()
    return float(re.search(r"^%s (\S+)$" % name, text, re.M).group(1))


def main():
    if len(sys.argv) != 5:
        sys.exit(__doc__)
    path, count, port, pid = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
    stl = open(path, "rb").read()
    faces = struct.unpack_from("<I", stl, 80)[0]
    before_rss, before_bytes = rss_mib(pid), metric(port, "quadgrasp_cache_bytes")
    ids = []
    for k in range(count):
        answer, _ = call(port, "/v1/plan", moved(stl, k + 1), "model/stl")
        ids.append(answer["mesh_id"])
    after_rss, after_bytes = rss_mib(pid), metric(port, "quadgrasp_cache_bytes")
    whole, shelved = metric(port, "quadgrasp_cache_entries"), metric(port, "quadgrasp_cache_shelved")
    print("%d meshes of %d faces: %d whole, %d shelved, %d dropped; cache bytes %.1f -> %.1f MiB, "
          "RSS %.1f -> %.1f MiB" % (count, faces, whole, shelved,
                                    metric(port, "quadgrasp_cache_shelf_drops"), before_bytes / 2**20,
                                    after_bytes / 2**20, before_rss, after_rss))
    per_face = {}
    for mesh_id in ids:
        try:
            status, _ = call(port, "/v1/meshes/" + mesh_id)
        except urllib.error.HTTPError:
            continue
        kind = "shelved" if status["segmentations"][0]["shelved"] else "whole"
        per_face.setdefault(kind, (mesh_id, status["bytes"] / faces))
    for kind, (mesh_id, b) in sorted(per_face.items()):
        print("one %s mesh (mesh + segmentation%s): %.0f B per face" %
              (kind, "" if kind == "shelved" else " + planning structures", b))
    if "shelved" in per_face:
        oldest = per_face["shelved"][0]  # the oldest shelved id still held
        answer, wall = call(port, "/v1/plan", json.dumps({"mesh_id": oldest}).encode())
        print("plan on a shelved id: wall %.1f ms (segment step %.1f, plan %.1f ms), %d grasps" %
              (wall, answer["timing_ms"]["segment"], answer["timing_ms"]["plan"],
               len(answer["grasps"])))
    answer, wall = call(port, "/v1/plan", moved(stl, count + 1000), "model/stl")
    print("cold plan of a new copy: wall %.1f ms (import %.1f, segment %.1f, plan %.1f ms)" %
          (wall, answer["timing_ms"]["import"], answer["timing_ms"]["segment"],
           answer["timing_ms"]["plan"]))


if __name__ == "__main__":
    main()
