#!/usr/bin/env python3
"""The report's 3D view in headless Chromium, used as a person would.

Runs `voxcap synth` and `voxcap run`, opens <out>/report.html from disk and drives Chromium over
its DevTools pipe (--remote-debugging-pipe: NUL-terminated JSON on fds 3 and 4, so the standard
library is enough). Checks: no console error or exception, the 3D view is not blank, a click on the
frame slider changes the picture, the voxel toggle changes it, and the joints the page shows for
the slider's frame equal joints.csv's. Exits 77 (ctest's skip) when Chromium or three.js is absent.

Usage: report_viewer_test.py VOXCAP_BINARY SOURCE_DIR
"""
import base64
import csv
import fcntl
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import time
import zlib

SKIP = 77
WIDTH, HEIGHT = 1100, 900
BLANK_TOLERANCE = 12  # grey levels: a pixel this close to the page's background counts as empty


def fail(message):
    print("FAIL: " + message)
    sys.exit(1)


def decode_png(data):
    """Pixels of an 8-bit RGB or RGBA PNG as (width, height, channels, bytes)."""
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        fail("the screenshot is not a PNG")
    pos, idat, width = 8, b"", 0
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
            if depth != 8 or colour not in (2, 6):
                fail("unexpected PNG format (depth %d, colour type %d)" % (depth, colour))
            channels = 3 if colour == 2 else 4
        elif kind == b"IDAT":
            idat += body
        pos += 12 + length
    raw = zlib.decompress(idat)
    stride = width * channels
    out = bytearray(height * stride)
    prev = bytearray(stride)
    for y in range(height):
        f = raw[y * (stride + 1)]
        line = bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride):
            a = line[x - channels] if x >= channels else 0
            b = prev[x]
            c = prev[x - channels] if x >= channels else 0
            if f == 1:
                line[x] = (line[x] + a) & 255
            elif f == 2:
                line[x] = (line[x] + b) & 255
            elif f == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif f == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        out[y * stride:(y + 1) * stride] = line
        prev = line
    return width, height, channels, bytes(out)


def pixels(png):
    w, h, ch, px = decode_png(png)
    return [px[i:i + 3] for i in range(0, w * h * ch, ch)]


def differing_fraction(a, b):
    return sum(1 for p, q in zip(a, b) if max(abs(p[i] - q[i]) for i in range(3)) > BLANK_TOLERANCE) / len(a)


class Browser:
    """Chromium driven over --remote-debugging-pipe."""

    def __init__(self, chromium):
        to_browser_r, self.to_browser = os.pipe()
        self.from_browser, from_browser_w = os.pipe()

        def plumb():
            # Chromium reads commands on fd 3 and writes replies on fd 4.
            r = fcntl.fcntl(to_browser_r, fcntl.F_DUPFD, 10)
            w = fcntl.fcntl(from_browser_w, fcntl.F_DUPFD, 10)
            os.dup2(r, 3)
            os.dup2(w, 4)

        self.profile = tempfile.mkdtemp(prefix="voxcap-chromium-")
        self.process = subprocess.Popen(
            [chromium, "--headless", "--no-sandbox", "--enable-unsafe-swiftshader",
             "--remote-debugging-pipe", "--user-data-dir=" + self.profile,
             "--window-size=%d,%d" % (WIDTH, HEIGHT), "about:blank"],
            preexec_fn=plumb, close_fds=False, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        os.close(to_browser_r)
        os.close(from_browser_w)
        self.buffer = b""
        self.next_id = 0
        self.session = None
        self.events = []

    def _read(self, deadline):
        while b"\0" not in self.buffer:
            if time.time() > deadline:
                fail("Chromium did not answer in time")
            chunk = os.read(self.from_browser, 1 << 16)
            if not chunk:
                fail("Chromium closed its DevTools pipe")
            self.buffer += chunk
        message, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(message)

    def call(self, method, params=None, timeout=60, session=True):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if session and self.session:
            message["sessionId"] = self.session
        os.write(self.to_browser, json.dumps(message).encode() + b"\0")
        deadline = time.time() + timeout
        while True:
            reply = self._read(deadline)
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    fail("%s: %s" % (method, reply["error"]))
                return reply.get("result", {})
            self.events.append(reply)

    def wait_event(self, method, timeout=60):
        deadline = time.time() + timeout
        for i, e in enumerate(self.events):
            if e.get("method") == method:
                return self.events.pop(i)
        while True:
            e = self._read(deadline)
            if e.get("method") == method:
                return e
            self.events.append(e)

    def evaluate(self, expression):
        r = self.call("Runtime.evaluate", {"expression": expression, "returnByValue": True})
        if "exceptionDetails" in r:
            fail("page script failed: %s: %s" % (expression, r["exceptionDetails"]))
        return r["result"].get("value")

    def screenshot(self, rect):
        clip = dict(rect, scale=1)
        return base64.b64decode(self.call("Page.captureScreenshot", {"format": "png", "clip": clip})["data"])

    def click(self, x, y):
        for kind in ("mousePressed", "mouseReleased"):
            self.call("Input.dispatchMouseEvent",
                      {"type": kind, "x": x, "y": y, "button": "left", "clickCount": 1})

    def close(self):
        try:
            self.call("Browser.close", session=False, timeout=10)
        except SystemExit:
            pass
        self.process.wait(timeout=30)

    def problems(self):
        """Console errors, uncaught exceptions and failed loads seen so far."""
        out = []
        for e in self.events:
            m, p = e.get("method"), e.get("params", {})
            if m == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                out.append("console.%s: %s" % (p["type"], [a.get("value") for a in p.get("args", [])]))
            elif m == "Runtime.exceptionThrown":
                out.append("exception: %s" % p.get("exceptionDetails", {}).get("text"))
            elif m == "Log.entryAdded" and p.get("entry", {}).get("level") == "error":
                out.append("log: %s" % p["entry"].get("text"))
        return out


def main():
    if len(sys.argv) != 3:
        fail(__doc__)
    voxcap, source = sys.argv[1], sys.argv[2]
    chromium = next((c for c in ("/usr/bin/chromium", "/usr/bin/chromium-browser",
                                 "/usr/bin/google-chrome") if os.path.exists(c)), None)
    if not chromium:
        print("SKIP: Debian's chromium is not installed (scripts/setup.sh installs it)")
        return SKIP
    work = tempfile.mkdtemp(prefix="voxcap-viewer-")
    try:
        return check(voxcap, source, chromium, work)
    finally:
        shutil.rmtree(work, ignore_errors=True)


def check(voxcap, source, chromium, work):
    subprocess.run([voxcap, "synth", "--motion", "builtin:walk", "--frames", "40", "--rig", "tri3",
                    "--out", work + "/ds", "--quiet"], check=True, stdout=subprocess.DEVNULL)
    subprocess.run([voxcap, "run", source + "/pipelines/track.yaml", "--dataset", work + "/ds",
                    "--out", work + "/out", "--quiet"], check=True, stdout=subprocess.DEVNULL)
    report = work + "/out/report.html"
    if not os.path.exists(work + "/out/viewer/data.js"):
        html = open(report).read()
        if "No 3D view" in html and "libjs-three" in html:
            print("SKIP: three.js is not installed (apt install libjs-three); the report says so")
            return SKIP
        fail("report.html has no 3D view and does not say why")

    b = Browser(chromium)
    try:
        return check_page(b, report, work)
    finally:
        if b.process.poll() is None:
            b.process.kill()
        shutil.rmtree(b.profile, ignore_errors=True)


def check_page(b, report, work):
    target = b.call("Target.createTarget", {"url": "about:blank"})["targetId"]
    b.session = b.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
    for domain in ("Runtime", "Log", "Page"):
        b.call(domain + ".enable")
    b.call("Emulation.setDeviceMetricsOverride",
           {"width": WIDTH, "height": HEIGHT, "deviceScaleFactor": 1, "mobile": False})
    b.call("Page.navigate", {"url": "file://" + os.path.abspath(report)})
    b.wait_event("Page.loadEventFired")
    deadline = time.time() + 30
    while not b.evaluate("!!(window.voxcapViewer && window.voxcapViewer.ready)"):
        if time.time() > deadline:
            fail("the viewer never became ready; problems: %s" % b.problems())
        time.sleep(0.2)
    time.sleep(0.5)  # a few animation frames

    rect = b.evaluate("(function(){var r=document.querySelector('#viewer-canvas canvas')"
                      ".getBoundingClientRect();return {x:r.left,y:r.top,width:r.width,height:r.height};})()")
    first = pixels(b.screenshot(rect))
    background = bytes([0xf4, 0xf4, 0xf4])
    drawn = differing_fraction(first, [background] * len(first))
    print("3D view: %.1f%% of its pixels drawn" % (100 * drawn))
    if drawn < 0.01:
        fail("the 3D view is blank (%.2f%% of pixels differ from the background)" % (100 * drawn))

    slider = b.evaluate("(function(){var r=document.getElementById('viewer-frame')"
                        ".getBoundingClientRect();return {x:r.left,y:r.top,width:r.width,height:r.height};})()")
    b.click(slider["x"] + 0.7 * slider["width"], slider["y"] + slider["height"] / 2)
    time.sleep(0.3)
    index = b.evaluate("window.voxcapViewer.index")
    if not index:
        fail("a click on the frame slider did not move it (index %s)" % index)
    moved = pixels(b.screenshot(rect))
    change = differing_fraction(first, moved)
    print("slider to index %d: %.2f%% of pixels changed" % (index, 100 * change))
    if change < 0.001:
        fail("moving the slider did not change the picture")

    toggle = b.evaluate("(function(){var r=document.getElementById('viewer-voxels')"
                        ".getBoundingClientRect();return {x:r.left+r.width/2,y:r.top+r.height/2};})()")
    b.click(toggle["x"], toggle["y"])
    time.sleep(0.3)
    if b.evaluate("document.getElementById('viewer-voxels').checked"):
        fail("a click on the voxel toggle did not untick it")
    hidden = pixels(b.screenshot(rect))
    if differing_fraction(moved, hidden) < 0.001:
        fail("hiding the voxels did not change the picture")

    frame = b.evaluate("window.voxcapViewer.frame()")
    shown = b.evaluate("window.voxcapViewer.shownJoints()")
    with open(work + "/out/joints.csv") as f:
        rows = {int(r["frame"]): r for r in csv.DictReader(f)}
    row = rows[frame]
    names = b.evaluate("window.VOXCAP_VIEWER.joint_names")
    worst = 0.0
    for name, position in zip(names, shown):
        cells = [row[name + "_" + a] for a in "xyz"]
        if cells[0] == "":
            if position is not None:
                fail("the page shows %s at frame %d, which joints.csv leaves empty" % (name, frame))
            continue
        if position is None:
            fail("the page hides %s at frame %d, which joints.csv has" % (name, frame))
        worst = max(worst, max(abs(float(c) - p) for c, p in zip(cells, position)))
    print("frame %d: %d joints shown, at most %.2g m from joints.csv" % (frame, len(shown), worst))
    if worst > 1e-9:
        fail("the joints shown differ from joints.csv by %g m" % worst)

    problems = b.problems()
    b.close()
    if problems:
        fail("the page logged problems: %s" % problems)
    print("PASS")
    return 0


if __name__ == "__main__":
    sys.exit(main())
