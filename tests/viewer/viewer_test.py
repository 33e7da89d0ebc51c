#!/usr/bin/env python3
"""The web viewer (issue 13) in a real browser against a real server on loopback.

Starts `quadgrasp serve` on a free loopback port and Debian's headless Chromium (WebGL
through SwiftShader), drives the page over the DevTools protocol (python3-websocket),
opens the shipped bottle by id, and checks: no console error or exception; the page drew
as many clusters (finest level) and grasps as the API returns for the same questions; a
click on a grasp selects it and shows its numbers; a re-score through the slider answers;
the screenshots are not blank (many colours, the mesh in the middle of the scene). Also a
table under the object and a box beside it (the plans asked with them), a file opened
through the page's file input, and a server with an API key: the browser sent to the key
page, and the viewer working once the key is given there.

  tests/viewer/viewer_test.py BIN_DIR SOURCE_DIR [SHOTS_DIR]

SHOTS_DIR keeps the screenshots (the README's: tests/viewer/screenshots). Exits 77
(skipped) with a message when
Chromium or python3-websocket is missing.
"""
import base64
import json
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request
import zlib

try:
    import websocket  # Debian python3-websocket
except ImportError:
    print("SKIP: python3-websocket is not installed (scripts/install-deps.sh installs it)")
    sys.exit(77)

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
if not CHROMIUM:
    print("SKIP: no chromium (scripts/install-deps.sh installs Debian's)")
    sys.exit(77)


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def post(url, body, content_type="application/json"):
    data = body if isinstance(body, bytes) else json.dumps(body).encode()
    req = urllib.request.Request(url, data=data, headers={"Content-Type": content_type})
    return json.load(urllib.request.urlopen(req, timeout=120))


def png_pixels(png):
    """(width, height, rows of RGB tuples) of an 8-bit RGB/RGBA non-interlaced PNG."""
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    pos, idat, width = 8, b"", 0
    while pos < len(png):
        length, kind = struct.unpack(">I4s", png[pos:pos + 8])
        chunk = png[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour, _, _, interlace = struct.unpack(">IIBBBBB", chunk)
            assert depth == 8 and colour in (2, 6) and interlace == 0, (depth, colour)
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += chunk
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    rows, prev = [], bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for i in range(stride):
            a = line[i - channels] if i >= channels else 0
            b = prev[i]
            c = prev[i - channels] if i >= channels else 0
            if f == 1:
                line[i] = (line[i] + a) & 255
            elif f == 2:
                line[i] = (line[i] + b) & 255
            elif f == 3:
                line[i] = (line[i] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append([tuple(line[x * channels:x * channels + 3]) for x in range(width)])
        prev = line
    return width, height, rows


class Page:
    """One tab over the DevTools protocol: commands, and the console errors seen."""

    def __init__(self, ws_url):
        self.ws = websocket.create_connection(ws_url, timeout=60)
        self.next_id = 0
        self.errors = []
        for domain in ("Runtime", "Log", "Page"):
            self.send(domain + ".enable")

    def send(self, method, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            message = json.loads(self.ws.recv())
            if message.get("id") == self.next_id:
                if "error" in message:
                    fail("%s: %s" % (method, message["error"]))
                return message.get("result", {})
            self.event(message)

    def event(self, message):
        method, params = message.get("method"), message.get("params", {})
        if method == "Runtime.exceptionThrown":
            self.errors.append(params["exceptionDetails"].get("text", "") + " " + json.dumps(
                params["exceptionDetails"].get("exception", {}).get("description", "")))
        elif method == "Runtime.consoleAPICalled" and params.get("type") == "error":
            self.errors.append(" ".join(str(a.get("value", a.get("description", "")))
                                        for a in params.get("args", [])))
        elif method == "Log.entryAdded" and params["entry"].get("level") == "error":
            self.errors.append(params["entry"].get("text", ""))

    def eval(self, expression):
        r = self.send("Runtime.evaluate", expression=expression, returnByValue=True,
                      awaitPromise=True)
        if "exceptionDetails" in r:
            fail("in the page: %s: %s" % (expression, r["exceptionDetails"]))
        return r["result"].get("value")

    def state(self):
        return self.eval("(() => { const a = document.getElementById('app');"
                         " return a ? Object.assign({}, a.dataset) : {status: 'absent'}; })()")

    def wait(self, condition, what, seconds=90):
        end = time.time() + seconds
        while time.time() < end:
            s = self.state()
            if s["status"] == "error":
                fail("the page says: " + s["error"])
            if condition(s):
                return s
            time.sleep(0.2)
        fail("timed out waiting for " + what + ": " + json.dumps(self.state()))

    def click(self, selector):
        box = self.eval("(() => { const e = document.querySelector(%s);"
                        " e.scrollIntoView({block: 'center'}); const r = e.getBoundingClientRect();"
                        " return [r.x + r.width / 2, r.y + r.height / 2]; })()"
                        % json.dumps(selector))
        for kind in ("mousePressed", "mouseReleased"):
            self.send("Input.dispatchMouseEvent", type=kind, x=box[0], y=box[1], button="left",
                      clickCount=1)

    def navigate(self, url):
        """Page.navigate, returning once the new document runs (the old one is marked)."""
        self.eval("window.__quadgrasp_old_page = true")
        self.send("Page.navigate", url=url)
        end = time.time() + 30
        while self.eval("window.__quadgrasp_old_page === true || document.readyState !== 'complete'"):
            if time.time() > end:
                fail("the page did not load " + url)
            time.sleep(0.05)

    def open_file(self, path):
        document = self.send("DOM.getDocument")
        node = self.send("DOM.querySelector", nodeId=document["root"]["nodeId"], selector="#file")
        self.send("DOM.setFileInputFiles", nodeId=node["nodeId"], files=[os.path.abspath(path)])

    def screenshot(self, path):
        png = base64.b64decode(self.send("Page.captureScreenshot", format="png")["data"])
        if path:
            with open(path, "wb") as f:
                f.write(png)
        return png


def check_not_blank(png, scene_left, label):
    """Many colours in the scene, and the mesh (not the background) in its middle."""
    width, height, rows = png_pixels(png)
    colours = set()
    for y in range(0, height, 4):
        for x in range(scene_left, width, 4):
            colours.add(rows[y][x])
    if len(colours) < 50:
        fail("%s: the screenshot has %d colours" % (label, len(colours)))
    background = rows[5][width - 5]
    cx, cy = (scene_left + width) // 2, height // 2
    middle = [rows[y][x] for y in range(cy - 40, cy + 40, 4) for x in range(cx - 40, cx + 40, 4)]
    off = sum(1 for p in middle if max(abs(p[i] - background[i]) for i in range(3)) > 30)
    if off < len(middle) // 2:
        fail("%s: the middle of the scene is mostly background (%d of %d pixels differ)"
             % (label, off, len(middle)))
    print("%s: %d colours, %d of %d pixels in the middle are not background"
          % (label, len(colours), off, len(middle)))


def start_server(bin_dir, log_path, args=()):
    log = open(log_path, "w+")
    server = subprocess.Popen([os.path.join(bin_dir, "quadgrasp"), "serve", "--listen",
                               "127.0.0.1:0", *args], stderr=log)
    for _ in range(200):
        log.seek(0)
        m = re.search(r'"event":"listening".*?"port":(\d+)', log.read())
        if m:
            return server, "http://127.0.0.1:%d" % int(m.group(1))
        time.sleep(0.05)
    server.kill()
    fail("the server did not start: " + open(log_path).read())


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    bin_dir, source = sys.argv[1], sys.argv[2]
    shots = sys.argv[3] if len(sys.argv) > 3 else None
    if shots:
        os.makedirs(shots, exist_ok=True)
    work = tempfile.mkdtemp(prefix="quadgrasp-viewer-")
    server = keyed = chrome = None
    try:
        server, base = start_server(bin_dir, os.path.join(work, "server.log"))
        bottle = open(os.path.join(source, "clients/meshes/pet_bottle.stl"), "rb").read()
        seg = post(base + "/v1/segment", bottle, "model/stl")
        mesh_id = seg["mesh_id"]
        clusters = len(seg["levels"][0]["clusters"])
        plain = post(base + "/v1/plan", {"mesh_id": mesh_id, "max_grasps": 10})
        on_table = post(base + "/v1/plan", {"mesh_id": mesh_id, "max_grasps": 10, "obstacles": [
            {"type": "plane", "point": [0, 0, seg["mesh"]["bbox_min"][2]], "normal": [0, 0, 1]}]})

        chrome = subprocess.Popen(
            [CHROMIUM, "--headless=new", "--no-sandbox", "--use-angle=swiftshader",
             "--enable-unsafe-swiftshader", "--window-size=1100,700", "--remote-debugging-port=0",
             "--user-data-dir=" + os.path.join(work, "profile"), "--no-first-run",
             "about:blank"], stderr=subprocess.PIPE, text=True)
        devtools = None
        for _ in range(300):
            line = chrome.stderr.readline()
            m = re.search(r"DevTools listening on (ws://\S+)", line)
            if m:
                devtools = m.group(1)
                break
        if not devtools:
            fail("chromium did not start its DevTools endpoint")
        # Keep reading its log, so that a full pipe never blocks the browser.
        threading.Thread(target=lambda: [None for _ in chrome.stderr], daemon=True).start()
        http = devtools.replace("ws://", "http://").split("/devtools/")[0]
        targets = json.load(urllib.request.urlopen(http + "/json/list"))
        page = Page([t for t in targets if t["type"] == "page"][0]["webSocketDebuggerUrl"])

        # 1. The shipped bottle through the page's file input, as a user opens it: as many
        # clusters and grasps as the API returns.
        page.navigate(base + "/viewer")
        page.wait(lambda s: s["status"] == "ready", "the empty page")
        page.open_file(os.path.join(source, "clients/meshes/pet_bottle.stl"))
        s = page.wait(lambda s: s["status"] == "ready" and s["grasps"] != "0", "the bottle")
        if page.eval("location.search") != "?mesh_id=" + mesh_id:
            fail("the page did not name the bottle's mesh id: " + page.eval("location.search"))
        if int(s["clusters"]) != clusters:
            fail("the page drew %s clusters, the API has %d" % (s["clusters"], clusters))
        if int(s["grasps"]) != len(plain["grasps"]):
            fail("the page drew %s grasps, the API returned %d" % (s["grasps"], len(plain["grasps"])))
        scene_left = int(page.eval("document.getElementById('scene').getBoundingClientRect().x"))
        check_not_blank(page.screenshot(shots and os.path.join(shots, "viewer_clusters.png")),
                        scene_left, "clusters")

        # 2. A click on the best CC2 grasp (the waist's) shows its numbers; its pressure
        # fields (two bands a pad) are drawn.
        pick = next((i for i, g in enumerate(plain["grasps"])
                     if g["contacts"][0]["condition"] == "CC2"), 0)
        page.click("tr.grasp[data-index='%d']" % pick)
        s = page.wait(lambda s: s["selected"] == str(pick), "the click on grasp %d" % pick)
        details = page.eval("document.getElementById('details').textContent")
        best = plain["grasps"][pick]
        index_mm = "%.2f" % (1000 * best["stability_index"])
        if "stability index " + index_mm not in details or best["contacts"][0]["condition"] not in details:
            fail("the details of grasp 0 do not show its numbers: " + details)
        page.eval("lookAtSelected()")
        time.sleep(0.5)
        check_not_blank(page.screenshot(shots and os.path.join(shots, "viewer_waist_pressure.png")),
                        scene_left, "selected grasp")

        # 3. Slid along its approach: scored again through /v1/score.
        page.eval("(() => { const s = document.getElementById('slide'); s.value = 3;"
                  " s.dispatchEvent(new Event('input')); })()")
        end = time.time() + 30
        while "slid 3" not in page.eval("document.getElementById('details').dataset.edit || ''"):
            if time.time() > end:
                fail("the slid grasp was not scored again")
            time.sleep(0.2)

        # 4. A table under the bottle: the plan is the API's with that plane.
        page.click("#table")
        s = page.wait(lambda s: s["status"] == "ready" and s.get("obstacles") == "1", "the table")
        if int(s["grasps"]) != len(on_table["grasps"]):
            fail("on a table the page drew %s grasps, the API returned %d"
                 % (s["grasps"], len(on_table["grasps"])))
        page.eval("frameTheMesh()")
        time.sleep(0.5)
        check_not_blank(page.screenshot(shots and os.path.join(shots, "viewer_table.png")),
                        scene_left, "on a table")
        # ... and a box beside it, typed into the obstacles field: the API's plan with both.
        beside = {"type": "box", "pose": {"position": [0.06, 0, 0.1]}, "size": [0.03, 0.2, 0.2]}
        crowded = post(base + "/v1/plan", {"mesh_id": mesh_id, "max_grasps": 10, "obstacles": [
            beside, {"type": "plane", "point": [0, 0, seg["mesh"]["bbox_min"][2]],
                     "normal": [0, 0, 1]}]})
        page.eval("document.getElementById('obstacles').value = %s" % json.dumps(json.dumps([beside])))
        page.click("#replan")
        s = page.wait(lambda s: s["status"] == "ready" and s.get("obstacles") == "2", "the box")
        if int(s["grasps"]) != len(crowded["grasps"]):
            fail("beside a box the page drew %s grasps, the API returned %d"
                 % (s["grasps"], len(crowded["grasps"])))

        # 5. By id (a mesh the service holds) and another file: a 12-triangle box, 6 planes.
        page.navigate(base + "/viewer?mesh_id=" + mesh_id)
        page.wait(lambda s: s["status"] == "ready" and s["grasps"] == str(len(plain["grasps"])),
                  "the bottle by id")
        box = os.path.join(work, "box.obj")
        with open(box, "w") as f:
            f.write("".join("v %g %g %g\n" % (x, y, z) for x in (0, 0.05) for y in (0, 0.04)
                            for z in (0, 0.06)))
            for a, b, c in [(1, 3, 7), (1, 7, 5), (2, 6, 8), (2, 8, 4), (1, 5, 6), (1, 6, 2),
                            (3, 4, 8), (3, 8, 7), (1, 2, 4), (1, 4, 3), (5, 7, 8), (5, 8, 6)]:
                f.write("f %d %d %d\n" % (a, b, c))
        page.open_file(box)
        s = page.wait(lambda s: s["status"] == "ready" and s["clusters"] == "6", "the box file")

        if page.errors:
            fail("console errors: " + "; ".join(page.errors))

        # 6. With --api-key-file: the viewer sends a browser to its key page; with the key
        # given there, it opens the bottle by id and its /v1 calls carry the key.
        key = "viewer/test=key"
        with open(os.path.join(work, "key.txt"), "w") as f:
            f.write(key + "\n")
        keyed, keyed_base = start_server(bin_dir, os.path.join(work, "keyed.log"),
                                         ("--api-key-file", os.path.join(work, "key.txt")))
        req = urllib.request.Request(keyed_base + "/v1/segment", data=bottle, headers={
            "Content-Type": "model/stl", "Authorization": "Bearer " + key})
        urllib.request.urlopen(req, timeout=120).read()
        page.navigate(keyed_base + "/viewer?mesh_id=" + mesh_id)
        if not page.eval("location.pathname") == "/viewer/login":
            fail("without the key the viewer did not send the browser to its key page: "
                 + page.eval("location.href"))
        page.eval("document.getElementById('key').value = %s" % json.dumps(key))
        page.eval("window.__quadgrasp_old_page = true")
        page.eval("document.querySelector('#login button').click()")
        end = time.time() + 30
        while page.eval("window.__quadgrasp_old_page === true || document.readyState !== 'complete'"):
            if time.time() > end:
                fail("the key page did not go back to the viewer")
            time.sleep(0.05)
        s = page.wait(lambda s: s["status"] == "ready" and s["grasps"] != "0", "the keyed viewer")
        if int(s["grasps"]) != len(plain["grasps"]):
            fail("behind the key the page drew %s grasps, the API returned %d"
                 % (s["grasps"], len(plain["grasps"])))
        if page.errors:
            fail("console errors behind the key: " + "; ".join(page.errors))
        print("OK: %d clusters and %d grasps drawn, the click and re-score answered, the table, a "
              "box, a file and the keyed viewer opened; no console error"
              % (clusters, len(plain["grasps"])))
    finally:
        for p in (chrome, server, keyed):
            if p:
                p.terminate()
                try:
                    p.wait(timeout=10)
                except subprocess.TimeoutExpired:
                    p.kill()
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    main()
