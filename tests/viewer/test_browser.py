# SPDX-License-Identifier: BSD-3-Clause
"""The viewer as a person sees it: a short `vkvio run --view`, its page opened in headless
Chromium (driven through the DevTools protocol over python3-websocket), the trajectory drawn,
a screenshot that is not blank and shows the trajectory's colour, and a console without errors."""
import base64
import io
import json
import os
import re
import shutil
import subprocess
import tempfile
import time

import pytest

from conftest import SOURCE_DIR, run_with_view

WEB = os.environ.get("VKVIO_WEB_DIR", os.path.join(SOURCE_DIR, "web", "viewer"))
TRAJECTORY_RGB = (0xFF, 0x88, 0x00)  # web/viewer/scene.js COLORS.trajectory


def chromium():
    for name in ("chromium", "chromium-browser", "google-chrome"):
        if shutil.which(name):
            return shutil.which(name)
    return None


class DevTools:
    """One page of a headless Chromium, driven over its DevTools WebSocket."""

    def __init__(self, binary, profile):
        self.proc = subprocess.Popen(
            [binary, "--headless=new", "--no-sandbox", "--disable-gpu-sandbox", "--use-angle=swiftshader",
             "--enable-unsafe-swiftshader", "--no-first-run", "--disable-extensions", "--window-size=1280,720",
             "--remote-debugging-port=0", f"--user-data-dir={profile}", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        browser_url = None
        end = time.time() + 30
        while time.time() < end and browser_url is None:
            line = self.proc.stderr.readline()
            match = re.search(r"DevTools listening on (ws://\S+)", line)
            browser_url = match.group(1) if match else None
        assert browser_url, "chromium did not start its DevTools endpoint"
        import urllib.request
        port = re.search(r":(\d+)/", browser_url).group(1)
        pages = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10))
        import websocket
        self.ws = websocket.create_connection(next(p for p in pages if p["type"] == "page")["webSocketDebuggerUrl"],
                                              timeout=30, suppress_origin=True)
        self.next_id = 0
        self.events = []

    def call(self, method, **params):
        self.next_id += 1
        self.ws.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            message = json.loads(self.ws.recv())
            if message.get("id") == self.next_id:
                assert "error" not in message, message
                return message["result"]
            self.events.append(message)

    def evaluate(self, expression):
        return self.call("Runtime.evaluate", expression=expression, returnByValue=True)["result"].get("value")

    def errors(self):
        found = []
        for e in self.events:
            p = e.get("params", {})
            if e.get("method") == "Runtime.consoleAPICalled" and p.get("type") == "error":
                found.append("console.error: " + " ".join(str(a.get("value", a.get("description"))) for a in p["args"]))
            elif e.get("method") == "Runtime.exceptionThrown":
                found.append("exception: " + p["exceptionDetails"].get("exception", {}).get("description", str(p)))
            elif e.get("method") == "Log.entryAdded" and p["entry"]["level"] == "error":
                found.append("log: " + p["entry"]["text"] + " " + p["entry"].get("url", ""))
        return found

    def close(self):
        self.ws.close()
        self.proc.terminate()
        self.proc.wait(20)


def test_the_page_draws_the_trajectory_without_console_errors(app, tmp_path):
    binary = chromium()
    if binary is None:
        pytest.skip("chromium is not installed (bash scripts/setup installs it)")
    if not os.path.isfile(os.path.join(WEB, "node_modules", "three", "build", "three.module.js")):
        pytest.skip(f"three.js is not installed in {WEB}/node_modules (bash scripts/setup runs npm ci there)")
    browser = DevTools(binary, tempfile.mkdtemp(dir=tmp_path))  # first: it takes longer to start than the run
    viewer = None
    try:
        browser.call("Runtime.enable")
        browser.call("Log.enable")
        browser.call("Page.enable")
        # 12 frames at a tenth of their pace: 5.5 s, so the page sees the run live, then its end.
        viewer = run_with_view(app, tmp_path / "run", "--realtime", "0.1", "--view-linger", "60")
        browser.call("Page.navigate", url=f"http://127.0.0.1:{viewer.port}/")
        end, state = time.time() + 40, {}
        while time.time() < end and not (state.get("poses", 0) >= 12 and state.get("images", 0) >= 1):
            time.sleep(0.2)
            state = browser.evaluate("window.vkvioViewerStats ? {...window.vkvioViewerStats} : {}") or {}
        assert state.get("poses", 0) >= 12 and state.get("images", 0) >= 1, (
            f"the page never drew the run: {state}; " + str(browser.evaluate("document.body.innerText")))
        time.sleep(1.0)  # a few animation frames with the whole path in view
        png = base64.b64decode(browser.call("Page.captureScreenshot", format="png")["data"])
        (tmp_path / "viewer.png").write_bytes(png)
        from PIL import Image
        import numpy as np
        pixels = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
        assert pixels.std() > 10, "the screenshot is blank"
        scene = pixels[40:, : pixels.shape[1] - 500]  # the 3D view: below the header, left of the aside
        near = (np.abs(scene - np.array(TRAJECTORY_RGB)).max(axis=2) <= 40).sum()
        assert near >= 30, f"the trajectory's colour is not in the 3D view ({near} pixels; {tmp_path / 'viewer.png'})"
        browser.evaluate("1")  # the events sent meanwhile
        assert browser.errors() == []
    finally:
        browser.close()
        if viewer:
            viewer.stop()
