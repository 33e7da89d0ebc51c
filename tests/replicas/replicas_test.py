#!/usr/bin/env python3
"""Two replicas behind a real nginx, sharing one real Redis (issue 14).

Starts, all unprivileged on loopback in a temporary directory: `redis-server` on a free
port, two `quadgrasp serve --store redis://...` replicas, and nginx with docker/nginx.conf
itself (its pid, log and listen lines and its upstream's server line rewritten to point
at the replicas). Then checks:
  1. a mesh POSTed through nginx, then 100 plans by id through nginx: all 200, answered
     by both replicas (X-Quadgrasp-Replica), all the same grasps;
  2. a replica SIGKILLed while plans run through nginx on 4 connections: no request lost;
  3. eight concurrent requests for one new mesh, four on each replica: one segmentation
     in all (the store's lock), the same answer on both;
  4. a corrupt value under a mesh key: refused (counted), a 404 by id, the server fine;
  5. Redis killed: requests that carry a mesh stay 200, an id nobody holds is a 404,
     /readyz says degraded; Redis restarted: both replicas use it again, unrestarted.

  tests/replicas/replicas_test.py BIN_DIR SOURCE_DIR

Exits 77 (skipped) with a message when redis-server or nginx is missing.
"""
import http.client
import json
import os
import re
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time

REDIS = shutil.which("redis-server") or "/usr/bin/redis-server"
NGINX = shutil.which("nginx") or "/usr/sbin/nginx"
for tool, name in ((REDIS, "redis-server"), (NGINX, "nginx")):
    if not os.access(tool, os.X_OK):
        print(f"SKIP: {name} is not installed (scripts/install-deps.sh installs it)")
        sys.exit(77)

BIN, SOURCE = sys.argv[1], sys.argv[2]
MESHES = os.path.join(SOURCE, "clients", "meshes")


LOGS = None  # the directory of the replicas' and nginx's logs, once there is one


def fail(message):
    print("FAIL: " + message)
    # What the processes said, so that a failure seen once can be understood.
    for name in sorted(os.listdir(LOGS)) if LOGS and os.path.isdir(LOGS) else []:
        if name.endswith(".log"):
            with open(os.path.join(LOGS, name), errors="replace") as f:
                tail = f.readlines()[-15:]
            print(f"--- {name} (last {len(tail)} lines)\n" + "".join(tail), end="")
    sys.stdout.flush()
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def request(port, method, path, body=None, content_type="application/json", timeout=60):
    """(status, headers, parsed JSON or text) of one request on a new connection."""
    conn = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    data = body if body is None or isinstance(body, bytes) else json.dumps(body).encode()
    conn.request(method, path, body=data, headers={"Content-Type": content_type} if data else {})
    r = conn.getresponse()
    raw = r.read()
    conn.close()
    try:
        parsed = json.loads(raw)
    except ValueError:
        parsed = raw.decode(errors="replace")
    return r.status, {k.lower(): v for k, v in r.getheaders()}, parsed


def mesh_file(name):
    with open(os.path.join(MESHES, name), "rb") as f:
        return f.read()


def ascii_stl(binary):
    """The same triangles as an ASCII STL: ~5x the bytes, more than nginx keeps in memory."""
    import struct
    n = struct.unpack_from("<I", binary, 80)[0]
    lines = ["solid big"]
    for i in range(n):
        v = struct.unpack_from("<12f", binary, 84 + 50 * i)
        lines.append("facet normal 0 0 0\nouter loop")
        lines += ["vertex %.9g %.9g %.9g" % v[3 + 3 * k:6 + 3 * k] for k in range(3)]
        lines.append("endloop\nendfacet")
    lines.append("endsolid big\n")
    return "\n".join(lines).encode()


def grasps_of(answer):
    return json.dumps(answer["grasps"], sort_keys=True)


def metric(port, name):
    _, _, text = request(port, "GET", "/metrics")
    m = re.search(r"^" + re.escape(name) + r" (\S+)$", text, re.M)
    return float(m.group(1)) if m else None


def resp(port, *args):
    """One Redis command over its protocol (RESP): the raw first line of the reply."""
    with socket.create_connection(("127.0.0.1", port), timeout=5) as s:
        out = b"*%d\r\n" % len(args)
        for a in args:
            a = a if isinstance(a, bytes) else str(a).encode()
            out += b"$%d\r\n%s\r\n" % (len(a), a)
        s.sendall(out)
        return s.recv(1 << 16)


def wait_for(condition, what, seconds=20):
    end = time.time() + seconds
    while time.time() < end:
        try:
            if condition():
                return
        except OSError:
            pass
        time.sleep(0.05)
    fail("timed out waiting for " + what)


class World:
    def __init__(self, tmp):
        self.tmp = tmp
        self.procs = []
        self.redis_port = free_port()
        self.redis = None
        self.replicas = {}  # name -> (process, port)

    def start_redis(self):
        self.redis = subprocess.Popen(
            [REDIS, "--port", str(self.redis_port), "--bind", "127.0.0.1", "--save", "",
             "--appendonly", "no", "--dir", self.tmp, "--maxmemory", "256mb",
             "--maxmemory-policy", "allkeys-lru"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        self.procs.append(self.redis)
        wait_for(lambda: resp(self.redis_port, "PING").startswith(b"+PONG"), "redis")

    def kill_redis(self):
        self.redis.kill()
        self.redis.wait()

    def start_replica(self, name):
        log = open(os.path.join(self.tmp, name + ".log"), "ab")
        p = subprocess.Popen(
            [os.path.join(BIN, "quadgrasp"), "serve", "--listen", "127.0.0.1:0",
             "--store", f"redis://127.0.0.1:{self.redis_port}/0", "--replica-name", name,
             "--workers", "2", "--import-pool", "1"],
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        self.procs.append(p)
        port = None
        for line in p.stderr:
            log.write(line)
            event = json.loads(line)
            if event.get("event") == "listening":
                port = event["port"]
                break
        check(port, name + " did not start")
        threading.Thread(target=lambda: [log.write(l) for l in p.stderr], daemon=True).start()
        self.replicas[name] = (p, port)
        return port

    def start_nginx(self, ports):
        with open(os.path.join(SOURCE, "docker", "nginx.conf")) as f:
            conf = f.read()
        servers = "".join(f"        server 127.0.0.1:{p} max_fails=2 fail_timeout=5s;\n"
                          for p in ports)
        conf, n = re.subn(r"^\s*server replica:8080 max_fails=2 fail_timeout=5s;\n", servers,
                          conf, flags=re.M)
        check(n == 1, "docker/nginx.conf: no `server replica:8080 ...;` line to point at the replicas")
        self.nginx_port = free_port()
        conf, n = re.subn(r"^\s*listen 8080;", f"        listen 127.0.0.1:{self.nginx_port};", conf,
                          flags=re.M)
        check(n == 1, "docker/nginx.conf: no `listen 8080;` line")
        t = self.tmp
        os.chmod(t, 0o755)  # run as root, nginx's workers are `nobody`: its temp dirs are here
        replaced = {"pid": f"pid {t}/nginx.pid;", "error_log": f"error_log {t}/error.log warn;",
                    "access_log": f"access_log {t}/access.log quadgrasp;\n"
                                  f"    client_body_temp_path {t}/body;\n"
                                  f"    proxy_temp_path {t}/proxy;\n"
                                  f"    fastcgi_temp_path {t}/fastcgi;\n"
                                  f"    uwsgi_temp_path {t}/uwsgi;\n"
                                  f"    scgi_temp_path {t}/scgi;"}
        for directive, line in replaced.items():
            conf, n = re.subn(r"^(\s*)" + directive + r" .*# test: replaced$",
                              lambda m: m.group(1) + line, conf, flags=re.M)
            check(n == 1, f"docker/nginx.conf: no `{directive} ...;  # test: replaced` line")
        path = os.path.join(t, "nginx.conf")
        with open(path, "w") as f:
            f.write(conf)
        p = subprocess.Popen([NGINX, "-p", t, "-c", path, "-g", "daemon off;"],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        self.procs.append(p)
        wait_for(lambda: request(self.nginx_port, "GET", "/healthz")[0] == 200, "nginx")
        return self.nginx_port

    def stop(self):
        for p in self.procs:
            if p.poll() is None:
                p.send_signal(signal.SIGTERM)
        for p in self.procs:
            try:
                p.wait(timeout=10)
            except subprocess.TimeoutExpired:
                p.kill()


def plans_by_id(nginx, mesh_id, count, connections, results, kill=None):
    """`count` plans by id through nginx on `connections` threads, into results."""
    lock = threading.Lock()
    done = [0]

    def worker():
        while True:
            with lock:
                if done[0] >= count:
                    return
                done[0] += 1
                n = done[0]
            if kill and n == kill[0]:
                kill[1]()
            try:
                status, headers, body = request(nginx, "POST", "/v1/plan",
                                                {"mesh_id": mesh_id, "max_grasps": 3})
                results.append((status, headers.get("x-quadgrasp-replica"),
                                grasps_of(body) if status == 200 else body))
            except OSError as e:
                results.append((0, None, str(e)))

    threads = [threading.Thread(target=worker) for _ in range(connections)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()


def main():
    global LOGS
    tmp = tempfile.mkdtemp(prefix="quadgrasp-replicas-")
    LOGS = tmp
    world = World(tmp)
    try:
        world.start_redis()
        a = world.start_replica("replica-a")
        b = world.start_replica("replica-b")
        nginx = world.start_nginx([a, b])
        print(f"redis :{world.redis_port}, replicas :{a} :{b}, nginx :{nginx}")

        # 1. One mesh in through nginx, then 100 plans by id through nginx.
        status, headers, seg = request(nginx, "POST", "/v1/segment", mesh_file("pet_bottle.stl"),
                                       "model/stl")
        check(status == 200, f"segment through nginx: {status} {seg}")
        mesh_id = seg["mesh_id"]
        first = headers.get("x-quadgrasp-replica")
        check(first in ("replica-a", "replica-b"), f"no replica header: {headers}")
        results = []
        plans_by_id(nginx, mesh_id, 100, 1, results)
        statuses = [r[0] for r in results]
        replicas = {r[1] for r in results}
        check(statuses == [200] * 100, f"plans by id: {sorted(set(statuses))} {results[:2]}")
        check(replicas == {"replica-a", "replica-b"}, f"answered only by {replicas}")
        check(len({r[2] for r in results}) == 1, "the replicas planned different grasps")
        other = "replica-b" if first == "replica-a" else "replica-a"
        other_port = world.replicas[other][1]
        check(metric(other_port, "quadgrasp_store_hits_total") >= 1,
              f"{other} did not read the mesh from the store")
        print(f"1. 100 plans by id: all 200, {sum(r[1] == 'replica-a' for r in results)} by a, "
              f"{sum(r[1] == 'replica-b' for r in results)} by b")
        big = ascii_stl(mesh_file("pet_bottle.stl"))
        status, _, seg_big = request(nginx, "POST", "/v1/segment", big, "model/stl")
        check(status == 200 and seg_big["mesh_id"] == mesh_id,
              f"a {len(big) >> 20} MB ASCII STL through nginx: {status} {str(seg_big)[:200]}")
        print(f"   the same bottle as a {len(big) / 1e6:.1f} MB ASCII STL through nginx: the same mesh id")

        # 2. A replica killed while plans run through nginx on 4 connections.
        results = []
        victim = world.replicas["replica-b"][0]
        plans_by_id(nginx, mesh_id, 200, 4, results, kill=(60, victim.kill))
        statuses = [r[0] for r in results]
        check(statuses == [200] * 200, f"with a replica killed: {sorted(set(statuses))} "
              f"{[r for r in results if r[0] != 200][:3]}")
        after = {r[1] for r in results[120:]}
        check(after == {"replica-a"}, f"answered after the kill by {after}")
        with open(os.path.join(tmp, "access.log")) as f:
            retried = sum(1 for line in f if re.search(r"upstream=\S+, ", line))
        print("2. replica-b SIGKILLed after 60 of 200 plans on 4 connections: all 200 "
              f"({retried} retried by nginx on the other replica)")
        b = world.start_replica("replica-b")  # on a new port: from here on, asked directly

        # 3. Eight concurrent requests for one new mesh, four on each replica.
        before = sum(metric(p, "quadgrasp_segmentations_total") for p in (a, b))
        body = mesh_file("tokkuri.stl")
        answers = []

        def cold(port):
            answers.append(request(port, "POST", "/v1/plan?max_grasps=3", body, "model/stl"))

        threads = [threading.Thread(target=cold, args=(p,)) for p in (a, b) * 4]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        check([s for s, _, _ in answers] == [200] * 8, f"cold: {[s for s, _, _ in answers]}")
        check(len({grasps_of(x) for _, _, x in answers}) == 1, "cold answers differ")
        segmentations = sum(metric(p, "quadgrasp_segmentations_total") for p in (a, b)) - before
        check(segmentations == 1, f"8 concurrent requests on 2 replicas ran {segmentations} "
              "segmentations (want 1)")
        print("3. 8 concurrent cold requests on 2 replicas: 1 segmentation")

        # 4. A corrupt value under a mesh key: a miss, counted, never a crash.
        status, _, seg = request(a, "POST", "/v1/segment", mesh_file("snowman.stl"), "model/stl")
        check(status == 200, f"snowman: {status}")
        snowman = seg["mesh_id"]
        key = "quadgrasp:mesh:" + snowman
        reply = resp(world.redis_port, "GETRANGE", key, 0, 15)
        check(b"QGMESH2" in reply, f"no stored mesh under {key}: {reply[:40]}")
        resp(world.redis_port, "SETRANGE", key, 200, "corrupted!")
        rejected = metric(b, "quadgrasp_store_rejected_total")
        status, _, problem = request(b, "POST", "/v1/plan", {"mesh_id": snowman})
        check(status == 404, f"plan on a corrupt stored mesh: {status} {problem}")
        check(metric(b, "quadgrasp_store_rejected_total") == rejected + 1, "not counted")
        check(request(b, "GET", "/healthz")[0] == 200, "replica-b down after a corrupt value")
        check(request(a, "POST", "/v1/plan", {"mesh_id": snowman})[0] == 200,
              "replica-a lost its own copy")
        print("4. a corrupt stored mesh: 404 on the other replica, rejected_total +1")

        # 5. Redis killed, then restarted.
        world.kill_redis()
        status, _, plan = request(a, "POST", "/v1/plan?max_grasps=3", mesh_file("hourglass.stl"),
                                  "model/stl")
        check(status == 200, f"a mesh with Redis down: {status} {plan}")
        status, _, _ = request(b, "POST", "/v1/plan", {"mesh_id": plan["mesh_id"]})
        check(status == 404, f"an id only replica-a holds, with Redis down: {status}")
        for name, port in (("replica-a", a), ("replica-b", b)):
            status, _, ready = request(port, "GET", "/readyz")
            check(status == 200 and ready.get("status") == "degraded",
                  f"{name} /readyz with Redis down: {status} {ready}")
        check(metric(a, "quadgrasp_store_errors_total") >= 1, "no store error counted")
        print("5. Redis killed: a mesh plans (200), an unknown id is 404, /readyz degraded")
        world.start_redis()
        time.sleep(1.2)  # past the store's retry interval
        for name, port in (("replica-a", a), ("replica-b", b)):
            status, _, ready = request(port, "GET", "/readyz")
            check(status == 200 and ready.get("status") == "ready",
                  f"{name} /readyz with Redis back: {status} {ready}")
        status, _, seg = request(a, "POST", "/v1/segment", mesh_file("box.stl"), "model/stl")
        check(status == 200, f"box: {status}")
        box = seg["mesh_id"]
        status, _, _ = request(b, "POST", "/v1/plan", {"mesh_id": box})
        check(status == 200, f"by id on the other replica after Redis restarted: {status}")
        # The snowman again, deleted first (from replica-a and the store: its stored value
        # was corrupted above), so that replica-a imports it and writes it afresh.
        check(request(a, "DELETE", "/v1/meshes/" + snowman)[0] in (200, 204), "DELETE snowman")
        status, _, seg = request(a, "POST", "/v1/segment", mesh_file("snowman.stl"), "model/stl")
        check(status == 200 and seg["mesh_id"] == snowman, f"snowman again: {status}")
        obstacle = {"type": "mesh", "mesh_id": seg["mesh_id"]}
        status, _, plan = request(b, "POST", "/v1/plan", {"mesh_id": box, "obstacles": [obstacle],
                                                         "object_pose": {"position": [0.5, 0, 0]}})
        check(status == 200, f"an obstacle by an id only the store holds: {status} {plan}")
        print("   Redis restarted: /readyz ready, a new mesh shared again (as the object and as an "
              "obstacle), no replica restarted")
        print("PASS")
    finally:
        world.stop()
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
