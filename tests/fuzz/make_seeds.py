#!/usr/bin/env python3
"""Writes the fuzz targets' committed seeds into tests/fuzz/corpus/<target>/: one or a few
small valid inputs each, so that every fuzzer starts past the first checks and ctest's
fuzz_replay_<target> has something to replay. tests/fuzz/run.sh adds the assimp test
models and the shipped meshes to its working corpora; the seeds here need nothing
installed but, for the shared-store values, a built quadgrasp and redis-server (they are
taken from a real store: a 12-triangle box posted to a real server).

  tests/fuzz/make_seeds.py BIN_DIR
"""
import json
import os
import shutil
import socket
import struct
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
CORPUS = os.path.join(HERE, "corpus")

BOX_V = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
BOX_F = [(0, 2, 1), (0, 3, 2), (4, 5, 6), (4, 6, 7), (0, 1, 5), (0, 5, 4),
         (1, 2, 6), (1, 6, 5), (2, 3, 7), (2, 7, 6), (3, 0, 4), (3, 4, 7)]


def box_stl_binary():
    out = b"quadgrasp seed".ljust(80, b" ") + struct.pack("<I", len(BOX_F))
    for f in BOX_F:
        out += struct.pack("<3f", 0, 0, 0)
        for i in f:
            out += struct.pack("<3f", *(0.01 * c for c in BOX_V[i]))
        out += b"\0\0"
    return out


def box_stl_ascii():
    lines = ["solid box"]
    for f in BOX_F:
        lines += ["facet normal 0 0 0", "outer loop"]
        lines += ["vertex %g %g %g" % tuple(0.01 * c for c in BOX_V[i]) for i in f]
        lines += ["endloop", "endfacet"]
    return ("\n".join(lines) + "\nendsolid box\n").encode()


def box_obj():
    return ("".join("v %g %g %g\n" % v for v in BOX_V) +
            "".join("f %d %d %d\n" % tuple(i + 1 for i in f) for f in BOX_F)).encode()


def box_off():
    return ("OFF\n8 12 0\n" + "".join("%g %g %g\n" % v for v in BOX_V) +
            "".join("3 %d %d %d\n" % f for f in BOX_F)).encode()


def box_ply_ascii():
    head = ("ply\nformat ascii 1.0\ncomment seed\nelement vertex 8\nproperty float x\n"
            "property float y\nproperty float z\nelement face 12\n"
            "property list uchar int vertex_indices\nend_header\n")
    return (head + "".join("%g %g %g\n" % v for v in BOX_V) +
            "".join("3 %d %d %d\n" % f for f in BOX_F)).encode()


def box_ply_binary():
    head = ("ply\nformat binary_little_endian 1.0\nelement vertex 8\nproperty float x\n"
            "property float y\nproperty float z\nelement face 12\n"
            "property list uchar int vertex_indices\nend_header\n").encode()
    body = b"".join(struct.pack("<3f", *v) for v in BOX_V)
    body += b"".join(struct.pack("<B3i", 3, *f) for f in BOX_F)
    return head + body


def box_glb():
    gltf = {"asset": {"version": "2.0"}, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
            "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
            "buffers": [{"byteLength": 8 * 12 + 12 * 3 * 2}],
            "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 96},
                            {"buffer": 0, "byteOffset": 96, "byteLength": 72}],
            "accessors": [{"bufferView": 0, "componentType": 5126, "count": 8, "type": "VEC3",
                           "min": [0, 0, 0], "max": [1, 1, 1]},
                          {"bufferView": 1, "componentType": 5123, "count": 36,
                           "type": "SCALAR"}]}
    j = json.dumps(gltf).encode()
    j += b" " * (-len(j) % 4)
    binary = b"".join(struct.pack("<3f", *v) for v in BOX_V)
    binary += b"".join(struct.pack("<3H", *f) for f in BOX_F)
    binary += b"\0" * (-len(binary) % 4)
    chunks = struct.pack("<I4s", len(j), b"JSON") + j + struct.pack("<I4s", len(binary), b"BIN\0") + binary
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


def canonical_mesh_seed():
    tet = [(0, 0, 0), (0.1, 0, 0), (0, 0.1, 0), (0, 0, 0.1)]
    faces = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    out = bytes([2, len(tet)]) + b"".join(struct.pack("<3f", *v) for v in tet)
    return out + b"".join(struct.pack("<3H", f[0] + 2, f[1], f[2]) for f in faces)


def worker_replies():
    ready = struct.pack("<II", 0x59445251, 2)
    tri = struct.pack("<9d", 0, 0, 0, 1, 0, 0, 0, 1, 0)
    ok = struct.pack("<IIIIQQ", 0x52494751, 2, 0, 0, 1, 0) + tri
    trailer = struct.pack("<IIQ", 0x444e4551, 0, 1 << 20)
    message = b"cannot read this file"
    error = struct.pack("<IIIIQQ", 0x52494751, 2, 1, 0, 0, len(message)) + message
    return {"ok_after_ready": b"\0" + ready + ok + trailer, "ok_pooled": b"\1" + ok + trailer,
            "error": b"\1" + error + trailer}


def json_requests():
    mesh = {"vertices": [list(v) for v in BOX_V], "faces": [list(f) for f in BOX_F]}
    grasp = {"position": [0, 0, 0.5], "orientation": [1, 0, 0, 0]}
    return {
        "segment": bytes([0]) + json.dumps({"mesh": mesh, "unit": "cm", "levels": [0.001, 0.004],
                                            "face_ids": True, "include": ["geometry"]}).encode(),
        "plan": bytes([1]) + json.dumps({
            "mesh_id": "0" * 64, "max_grasps": 3, "gripper": {"pad_width": 0.02, "friction": 0.5},
            "obstacles": [{"type": "plane", "point": [0, 0, 0], "normal": [0, 0, 1]},
                          {"type": "box", "pose": {"position": [0.2, 0, 0]}, "size": [0.1, 0.1, 0.1]}],
            "object": {"mass": 0.3}, "support": "lowest", "rank_by": "robust_index",
            "pose_tolerance": {"position": 0.005}, "include": ["pressure"]}).encode(),
        "score": bytes([2]) + json.dumps({"mesh_id": "0" * 64, "grasp": {"pose": grasp}}).encode(),
        "gripper": bytes([3]) + json.dumps({"max_opening": 0.08, "pad_width": 0.02,
                                            "pad_length": 0.03, "friction": 0.6}).encode(),
        "scene": bytes([4]) + json.dumps({"obstacles": [{"type": "mesh", "mesh": mesh}],
                                          "object_pose": grasp}).encode(),
        "pose": bytes([5]) + json.dumps({"matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}).encode(),
        "grasp": bytes([6]) + json.dumps({"pose": grasp, "source": {"level": 0, "clusters": [1, 2]}}).encode(),
    }


def stored_values(bin_dir):
    """The box's stored mesh and segmentation, from a real server and a real Redis."""
    redis = shutil.which("redis-server")
    quadgrasp = os.path.join(bin_dir, "quadgrasp")
    if not redis or not os.access(quadgrasp, os.X_OK):
        print("skipping the stored values: no redis-server or no " + quadgrasp)
        return {}
    tmp = tempfile.mkdtemp()
    sock = os.path.join(tmp, "redis.sock")
    r = subprocess.Popen([redis, "--port", "0", "--unixsocket", sock, "--save", "", "--dir", tmp],
                         stdout=subprocess.DEVNULL)
    s = subprocess.Popen([quadgrasp, "serve", "--listen", "127.0.0.1:0", "--store", "unix://" + sock],
                         stderr=subprocess.PIPE)
    port = json.loads(s.stderr.readline())["port"]
    try:
        import http.client
        c = http.client.HTTPConnection("127.0.0.1", port, timeout=30)
        c.request("POST", "/v1/segment?levels=0.001,0.004", box_stl_binary(), {"Content-Type": "model/stl"})
        mesh_id = json.loads(c.getresponse().read())["mesh_id"]

        def get(key):
            with socket.socket(socket.AF_UNIX) as u:
                u.connect(sock)
                u.sendall(b"*2\r\n$3\r\nGET\r\n$%d\r\n%s\r\n" % (len(key), key.encode()))
                data = b""
                while not data.endswith(b"\r\n") or data.count(b"\r\n") < 2:
                    data += u.recv(65536)
                n = int(data[1:data.index(b"\r\n")])
                start = data.index(b"\r\n") + 2
                return data[start:start + n]

        mesh = get("quadgrasp:mesh:" + mesh_id)
        seg = get("quadgrasp:seg:%s:0.001,0.0040000000000000001" % mesh_id)
        # The fuzz target seals its input itself: the seed is the value without its digest.
        return {"stored_mesh": {"box": mesh}, "stored_segmentation": {"box": seg[:-32]}}
    finally:
        s.terminate()
        r.terminate()
        s.wait()
        r.wait()
        shutil.rmtree(tmp, ignore_errors=True)


def main():
    bin_dir = sys.argv[1] if len(sys.argv) > 1 else "build/bin"
    seeds = {
        "precheck_stl": {"binary": box_stl_binary(), "ascii": box_stl_ascii()},
        "precheck_obj": {"box": box_obj()},
        "precheck_ply": {"ascii": box_ply_ascii(), "binary": box_ply_binary()},
        "precheck_off": {"box": box_off()},
        "precheck_glb": {"box": box_glb()},
        "canonical_mesh": {"tetrahedron": canonical_mesh_seed()},
        "worker_reply": worker_replies(),
        "json_request": json_requests(),
        "base64": {"text": b"aGVsbG8gd29ybGQ=", "padded": b"YQ==", "bytes": bytes(range(256))},
        "query": {"segment": b"\0levels=0.001,0.004&face_ids=true&unit=mm&include=geometry",
                  "plan": b"\1max_grasps=3&support=lowest&mass=0.35&pose_tolerance=0.005&rank_by=robust_index",
                  "octet": b"\3format=stl&levels=0.002"},
        "headers": {"viewer": b"/viewer/index.html\na=1; quadgrasp_api_key=k%20e%2Fy\nreq-1:2.3\n1234\nmodel/stl; charset=x",
                    "api": b"/v1/plan\n\n\n0\napplication/json"},
        "assimp": {"stl": b"\0" + box_stl_binary(), "obj": b"\1" + box_obj(), "ply": b"\2" + box_ply_ascii(),
                   "off": b"\3" + box_off(), "glb": b"\4" + box_glb()},
    }
    seeds.update(stored_values(bin_dir))
    for target, files in seeds.items():
        d = os.path.join(CORPUS, target)
        os.makedirs(d, exist_ok=True)
        for name, data in files.items():
            with open(os.path.join(d, name), "wb") as f:
                f.write(data)
    print("seeds:", ", ".join(f"{t} {len(f)}" for t, f in seeds.items()))


if __name__ == "__main__":
    main()
