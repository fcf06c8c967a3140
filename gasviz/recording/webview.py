"""A recording in rerun's web viewer, for machines without a display: served
on the loopback address only, and (for the docs' pictures and the tests)
photographed in headless Chromium."""

import os
import signal
import socket
import subprocess
import sys
import time
import urllib.parse
from pathlib import Path

WEB_PORT, GRPC_PORT = 9090, 9876  # rerun's defaults
BROWSER = "/usr/bin/chromium"
# Software WebGL: this is how the viewer draws in a browser without a GPU.
BROWSER_FLAGS = [
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--no-sandbox",
    "--disable-gpu-sandbox",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]


def port_in_use(port):
    with socket.socket() as s:
        return s.connect_ex(("127.0.0.1", port)) == 0


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class WebViewer:
    """`rerun --serve-web` for one recording, bound to 127.0.0.1, in a process
    group of its own so that stopping it ends the viewer's server too (the
    `rerun` command is a Python wrapper around the binary that serves)."""

    def __init__(self, path, web_port=WEB_PORT, grpc_port=GRPC_PORT):
        for port, what in ((web_port, "web viewer"), (grpc_port, "gRPC")):
            if port_in_use(port):
                raise OSError(f"port {port} (the {what}'s) is already in use on 127.0.0.1")
        self.path, self.web_port, self.grpc_port = path, web_port, grpc_port
        self.process = None

    @property
    def url(self):
        source = f"rerun+http://127.0.0.1:{self.grpc_port}/proxy"
        return f"http://127.0.0.1:{self.web_port}/?url={urllib.parse.quote(source, safe='')}"

    def start(self, timeout=30.0):
        self.process = subprocess.Popen(
            [
                sys.executable,
                "-m",
                "rerun",
                "--serve-web",
                "--bind",
                "127.0.0.1",
                "--web-viewer-port",
                str(self.web_port),
                "--port",
                str(self.grpc_port),
                str(self.path),
            ],
            stdout=subprocess.DEVNULL,
            stderr=subprocess.PIPE,
            start_new_session=True,
        )
        deadline = time.monotonic() + timeout
        while not (port_in_use(self.web_port) and port_in_use(self.grpc_port)):
            if self.process.poll() is not None:
                raise OSError(f"rerun --serve-web stopped: {self.process.stderr.read().decode().strip()[-500:]}")
            if time.monotonic() > deadline:
                self.stop()
                raise OSError(f"rerun --serve-web did not start within {timeout:g} s")
            time.sleep(0.1)
        return self

    def wait(self):
        return self.process.wait()

    def stop(self):
        if self.process is not None and self.process.poll() is None:
            try:
                os.killpg(self.process.pid, signal.SIGTERM)
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                os.killpg(self.process.pid, signal.SIGKILL)
                self.process.wait()
            except ProcessLookupError:
                pass
        self.process = None

    def __enter__(self):
        return self.start()

    def __exit__(self, *exc):
        self.stop()


STILL_SECONDS = 3.0  # a view that has not changed for this long is drawn


def screenshot(path, png, size=(1600, 1000), settle=25.0, browser=BROWSER):
    """Open the recording at `path` in rerun's web viewer in headless Chromium
    and save what it shows as `png` once it has finished drawing: from `settle`
    seconds on (software WebGL takes that long to load the viewer and draw every
    view), the first picture that is the same as one taken STILL_SECONDS
    before it, or the last one at 3 times `settle` (a loaded machine draws
    slower), each waited for as long as `settle` again (a million discs keep
    software rendering busy for minutes). Needs the `playwright` package and
    a Chromium at `browser`; never downloads one."""
    from playwright.sync_api import sync_playwright

    with WebViewer(path, free_port(), free_port()) as viewer, sync_playwright() as p:
        chromium = p.chromium.launch(executable_path=browser, headless=True, args=BROWSER_FLAGS)
        try:
            page = chromium.new_page(viewport={"width": size[0], "height": size[1]})
            page.goto(viewer.url)
            time.sleep(settle)
            deadline = time.monotonic() + 2.0 * settle
            picture = page.screenshot(timeout=max(30.0, settle) * 1000.0)
            while time.monotonic() < deadline:
                time.sleep(STILL_SECONDS)
                picture, before = page.screenshot(timeout=max(30.0, settle) * 1000.0), picture
                if picture == before:
                    break
            Path(png).write_bytes(picture)
        finally:
            chromium.close()
