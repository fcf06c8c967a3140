"""A notebook in JupyterLab in headless Chromium, for the tests that click in the
notebook's viewer as a user does (and for the screenshots in docs/figures)."""

import contextlib
import os
import subprocess
import sys
import time

import nbformat
import numpy as np

from gasviz.recording import webview


@contextlib.contextmanager
def notebook_page(folder, cells, height=1700, run=None):
    """JupyterLab on 127.0.0.1 (a token, its config in `folder`) showing a notebook of `cells` (code),
    the first `run` of them run (all by default); yields the Playwright page."""
    from playwright.sync_api import sync_playwright

    notebook = nbformat.v4.new_notebook()
    notebook.cells = [nbformat.v4.new_code_cell(cell) for cell in cells]
    notebook.metadata["kernelspec"] = {"name": "python3", "display_name": "Python 3", "language": "python"}
    (folder / "notebooks").mkdir()
    nbformat.write(notebook, folder / "notebooks" / "app.ipynb")
    port, token = webview.free_port(), "gasviz-test-token"
    lab = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "jupyter",
            "lab",
            "--no-browser",
            "--ip=127.0.0.1",
            f"--port={port}",
            f"--IdentityProvider.token={token}",
            f"--ServerApp.root_dir={folder / 'notebooks'}",
            "--ServerApp.allow_root=True",
            "--LabApp.expose_app_in_browser=True",
        ],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
        env={
            **os.environ,
            "JUPYTER_CONFIG_DIR": str(folder / "config"),
            "JUPYTER_RUNTIME_DIR": str(folder / "runtime"),
        },
    )
    try:
        deadline = time.monotonic() + 60
        while not webview.port_in_use(port):
            assert time.monotonic() < deadline and lab.poll() is None, "JupyterLab did not start"
            time.sleep(0.2)
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path=webview.BROWSER, headless=True, args=webview.BROWSER_FLAGS)
            page = browser.new_page(viewport={"width": 1400, "height": height})
            page.goto(f"http://127.0.0.1:{port}/lab/tree/app.ipynb?token={token}")
            page.wait_for_function(
                "() => { const w = window.jupyterapp && window.jupyterapp.shell.currentWidget;"
                " return w && w.sessionContext && w.sessionContext.session &&"
                " w.sessionContext.session.kernel; }",
                timeout=120_000,
            )
            time.sleep(2)
            if run is None:
                page.evaluate("window.jupyterapp.commands.execute('notebook:run-all-cells')")
            for k in range(run or 0):
                run_cell(page, k)
            yield page
            browser.close()
    finally:
        os.killpg(lab.pid, 15)
        lab.wait(timeout=30)


def shot(page, path):
    """The page's screenshot at `path`, as an RGB array of floats."""
    from PIL import Image

    page.mouse.move(5, 5)  # nothing hovered
    page.screenshot(path=str(path))
    return np.asarray(Image.open(path).convert("RGB")).astype(float)


def click(page, x, y):
    """A click at screen point (x, y), hovered first: rerun picks what is under the pointer a frame or
    two after it moves there."""
    for dx in (0, 1):
        page.mouse.move(x + dx, y)
        time.sleep(1.5)
    page.mouse.click(x + 1, y)


def run_cell(page, k):
    """Run the notebook's cell number k (from 0)."""
    page.evaluate(
        f"() => {{ const nb = window.jupyterapp.shell.currentWidget; nb.content.activeCellIndex = {k};"
        " return window.jupyterapp.commands.execute('notebook:run-cell'); }"
    )


def button(page, text):
    """The notebook's widget button showing `text`, once it is enabled."""
    found = page.locator("button.jupyter-button", has_text=text)
    found.wait_for(timeout=120_000)
    page.wait_for_function(
        "text => [...document.querySelectorAll('button.jupyter-button')].some(b => "
        "b.textContent.includes(text) && !b.disabled)",
        arg=text,
        timeout=120_000,
    )
    return found
