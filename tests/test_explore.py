"""The notebook app (gasviz.explore): controls made from the scenes' declarations,
runs streamed into the embedded viewer, a picked disc's story, the frame at a
time, the example notebook run headless, and the whole in JupyterLab in a browser."""

import importlib.util
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from rerun.chunk import RrdReader

from gasviz.recording import webview
from gasviz.recording.record import Recorder
from gasviz.scenes import SCENES, CraterScene, EquilibriumScene, run_scene
from gasviz.scenes.parameters import resolve

from .test_recording import Recording

widgets = pytest.importorskip("ipywidgets")
explore = pytest.importorskip("gasviz.explore")
ROOT = Path(__file__).resolve().parent.parent
CRATER = dict(n=300, seed=2)


@pytest.mark.parametrize("name", list(SCENES))
def test_every_parameter_gets_a_control_showing_its_value(name):
    scene = SCENES[name]
    app = explore.Explorer(name)
    assert list(app.controls) == [p.name for p in scene.PARAMETERS]
    wanted = resolve(scene.PARAMETERS, scene.PRESETS["standard"], {}, name)
    shown = app.values()
    for p in scene.PARAMETERS:
        value = wanted[p.name]
        assert (list(value) if isinstance(value, tuple) else value) == pytest.approx(shown[p.name]), p.name
        widget = app.controls[p.name]
        assert widget.description.startswith(p.name.replace("_", " "))
        assert not p.unit or widget.description.endswith(f"({p.unit})")
        if p.kind == "choice":
            assert isinstance(widget, widgets.Dropdown) and list(widget.options) == list(p.choices)
        elif p.kind == "flag":
            assert isinstance(widget, widgets.Checkbox)
        elif p.kind == "number" and not p.optional and value > 0:
            assert isinstance(widget, (widgets.FloatSlider, widgets.FloatLogSlider)), p.name
            low, high = widget.min, widget.max
            if isinstance(widget, widgets.FloatLogSlider):
                low, high = 10**low, 10**high
            assert p.low <= low <= value <= high <= p.high, (p.name, low, value, high)


def test_a_closed_range_is_a_linear_slider_over_all_of_it():
    xi = explore.Explorer("crater").controls["xi"]
    assert isinstance(xi, widgets.FloatSlider) and (xi.min, xi.max) == (0.0, 1.0)


def test_a_quality_shows_its_preset_and_a_run_uses_what_is_shown():
    app = explore.Explorer("equilibrium")
    app.quality.value = "draft"
    assert app.values()["n"] == EquilibriumScene.PRESETS["draft"]["n"]
    assert app.values()["collisions_per_disc"] == EquilibriumScene.PRESETS["draft"]["collisions_per_disc"]
    app.controls["seed"].value = 7  # the user's own edit: no preset sets the seed
    app.quality.value = "standard"
    assert app.values()["n"] == 50_000 and app.values()["seed"] == 7
    app.run(n=400, collisions_per_disc=2.0)
    assert app.current.scene.n == 400 and app.current.scene.seed == 7 and app.values()["n"] == 400


def test_bad_values_name_the_parameter():
    with pytest.raises(ValueError, match="xi"):
        explore.Explorer("crater", xi=1.5)
    with pytest.raises(ValueError, match="xi must be from 0 to 1, got 1.5"):
        explore.Explorer("crater").run(xi=1.5)
    app = explore.Explorer("dissipation")
    app.controls["xis"].value = "1, zero"
    with pytest.raises(ValueError, match="xis"):
        app.run()


def crater_app():
    app = explore.Explorer("crater", **CRATER)
    summary = app.run()
    return app, summary


def test_a_picked_disc_tells_its_story_from_the_run():
    app, summary = crater_app()
    # The same run alone: the projectile's collisions and speed at the end.
    ends = {}
    scene = CraterScene(**CRATER)
    run_scene(
        scene,
        observer=lambda frame, run, prefix: ends.update(
            counts=run.simulation.collision_counts, velocity=frame.velocities[scene.n]
        ),
    )
    before = app.facts.value
    story = app.select(scene.n)  # the projectile: the disc after the bed's
    assert story["species"] == "projectile" and story["mass"] == scene.mass_ratio
    assert story["radius"] == pytest.approx(scene.radius_ratio * scene.radius)
    assert story["collisions"][-1] == ends["counts"][scene.n] > 0
    assert story["speed"][-1] == pytest.approx(np.hypot(*ends["velocity"]), rel=1e-6)
    assert np.all(np.diff(story["collisions"]) >= 0) and len(story["time"]) == summary["frames"]
    assert app.facts.value != before and f"<b>{story['collisions'][-1]}</b> collisions" in app.facts.value
    assert app.plot.value[:4] == b"\x89PNG"
    bed = app.select(7)
    assert bed["species"] == "bed" and bed["mass"] == 1.0
    with pytest.raises(ValueError, match="disc must be a whole number from 0 to 300, got 9999"):
        app.select(9999)
    by_name = app.select("projectile")  # the disc the scene follows, by its name
    assert by_name["disc"] == scene.n and by_name["now"]["collisions"] == int(story["collisions"][-1])
    assert all(type(v) in (int, float) for v in by_name["now"].values())  # plain numbers, as a notebook shows them
    with pytest.raises(ValueError, match="the name of one the scene follows \\('projectile'\\), got 'bed'"):
        app.select("bed")


def test_at_time_gives_the_recorded_energies_of_that_frame(tmp_path):
    app, _ = crater_app()
    path = tmp_path / "crater.rrd"
    run_scene(CraterScene(**CRATER), Recorder(path))
    recording = Recording(path)
    bed = dict(recording.rows("/energy/bed", "Scalars:scalars"))
    projectile = dict(recording.rows("/energy/projectile", "Scalars:scalars"))
    times = app.runs[-1].parts[""].times
    k = len(times) // 2
    numbers = app.at_time(times[k] + 0.4 * (times[k + 1] - times[k]))  # between frames: the one before
    assert numbers["time"] == times[k]
    assert numbers["energy/bed"] == pytest.approx(bed[k][0], rel=1e-12)
    assert numbers["energy/projectile"] == pytest.approx(projectile[k][0], rel=1e-12)
    assert "crater/displaced" in numbers and f"t = {times[k]:.4g}" in app.frame_numbers.value
    app.select(CRATER["n"])
    assert app.story()["time"][-1] == times[k]  # the story stops at the panel's time


def test_the_run_streams_into_the_viewer_and_a_new_run_is_a_new_recording(tmp_path):
    app, _ = crater_app()
    sent = [buffers[0] for _, buffers in app.viewer._viewer._event_queue if buffers]  # no browser: queued
    assert sent and all(b[:4] == b"RRF2" for b in sent)
    entities = set()
    for k, data in enumerate(sent):
        (tmp_path / f"{k}.rrd").write_bytes(data)
        try:
            entities.update(RrdReader(str(tmp_path / f"{k}.rrd")).store().schema().entity_paths())
        except Exception:  # a message that holds no recording's data (the blueprint's)
            pass
    assert {"/box/discs", "/energy/bed", "/energy/projectile", "/crater/displaced"} <= entities
    first = app.runs[-1].recording_id
    app.run(xi=0.9)
    assert app.controls["xi"].value == 0.9 and app.runs[-1].scene.xi == 0.9
    assert len(app.runs) == 2 and app.runs[-1].recording_id != first


def test_viewer_events_drive_the_panel():
    import rerun.notebook as rrn

    app, _ = crater_app()
    rid = app.runs[-1].recording_id
    app._on_event(
        rrn.SelectionChangeEvent(
            application_id="gasviz",
            recording_id=rid,
            segment_id=None,
            items=[rrn.EntitySelectionItem(entity_path="/box/discs", instance_id=CRATER["n"])],
        )
    )
    assert app.picked == ("", CRATER["n"]) and "projectile" in app.facts.value
    app.select(3)
    # A click on the projectile's label (its velocity's) picks the projectile too.
    app._on_event(
        rrn.SelectionChangeEvent(
            application_id="gasviz",
            recording_id=rid,
            segment_id=None,
            items=[
                rrn.EntitySelectionItem(
                    entity_path="/box/projectile/velocity", instance_id=0, position=[0.5, -0.7, 0.0]
                )
            ],
        )
    )
    assert app.picked == ("", CRATER["n"])
    app._on_event(
        rrn.TimelineChangeEvent(
            application_id="gasviz", recording_id=rid, segment_id=None, timeline="sim_time", time=0.02e9
        )
    )
    assert app.time == pytest.approx(0.02)
    app._on_event(rrn.TimeUpdateEvent(application_id="gasviz", recording_id=rid, segment_id=None, time=0.04e9))
    assert app.time == pytest.approx(0.04) and "t = 0.04" in app.frame_numbers.value


def test_without_the_extra_the_import_says_how_to_install_it():
    code = (
        "import sys; sys.modules['ipywidgets'] = None\n"
        "try:\n    import gasviz.explore\nexcept ModuleNotFoundError as e:\n    print(e)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == 'gasviz.explore needs the notebook extra: pip install -e ".[notebook]"'


def test_the_example_notebook_runs_headless_and_reaches_the_viewers():
    import nbclient
    import nbformat

    notebook = nbformat.read(ROOT / "examples" / "explore.ipynb", as_version=4)
    assert all(not cell.get("outputs") for cell in notebook.cells if cell.cell_type == "code")  # saved without
    notebook.cells.append(
        nbformat.v4.new_code_cell(
            "print(sum(len(b[0]) for app in (crater, gas, mixture, cooling) "
            "for _, b in app.viewer._viewer._event_queue if b) > 0, len(scan.rows))"
        )
    )
    nbclient.NotebookClient(
        notebook, timeout=300, kernel_name="python3", resources={"metadata": {"path": str(ROOT / "examples")}}
    ).execute()
    outputs = [o for cell in notebook.cells if cell.cell_type == "code" for o in cell.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    shown = " ".join(o.get("data", {}).get("text/plain", "") for o in outputs)
    assert "projectile" in shown and "np." not in shown  # plain numbers, not np.int32(436)
    views = [o for o in outputs if "application/vnd.jupyter.widget-view+json" in o.get("data", {})]
    assert len(views) == 4 * 3 + 1  # each Explorer: its controls, its viewer, its panel; the scan
    assert notebook.cells[-1].outputs[-1]["text"].split() == ["True", "2"]


BROWSER_READY = importlib.util.find_spec("playwright") is not None and os.path.exists(webview.BROWSER)


CRATER_RESULTS = """import json
log = crater.runs[-1]
frames = log.parts[""].positions
k = next((k for k, p in enumerate(frames) if len(p) > log.scene.n + 1), None)
print("RESULTS" + json.dumps({"changes": log.summary["runs"][0].get("changes"),
      "status": crater.status.value + " / " + crater.live.status.value,
      "first": None if k is None else frames[k][log.scene.n + 1].tolist(),
      "radius": log.scene.radius * log.scene.radius_ratio}))
"""
GAS_RESULTS = """import json
log = gas.runs[-1]
changes = log.summary["runs"][0].get("changes") or []
energies = [s["energy/total"] for s in log.parts[""].scalars]
h = log.parts[""].times.index(changes[0]["time"]) if changes else 0
print("RESULTS" + json.dumps({"changes": changes, "step": energies[h + 1] / energies[h],
      "before": energies[h] / energies[0], "after": energies[-1] / energies[h + 1]}))
"""


@pytest.mark.slow  # JupyterLab and a software-rendered browser: 40-50 s
@pytest.mark.skipif(not BROWSER_READY, reason=f"needs playwright and Chromium at {webview.BROWSER} (.ci/run)")
def test_in_jupyterlab_a_click_on_a_disc_fills_the_panel(tmp_path):
    """JupyterLab on 127.0.0.1 with a token, the notebook run in headless
    Chromium, the embedded viewer drawn, the projectile clicked in it."""
    from gasviz.recording.picture import species_colour

    from playwright.sync_api import TimeoutError as PlaywrightTimeout

    from .lab import click, notebook_page, shot
    from .test_viewer import coloured, inside_walls

    cells = [
        'from gasviz.explore import Explorer\ncrater = Explorer("crater", n=400, height=520)\ncrater',
        "crater.run();",
    ]
    with notebook_page(tmp_path, cells) as page:
        page.get_by_text("run 1:").wait_for(timeout=120_000)
        page.get_by_text("Pick a disc in the viewer").wait_for(timeout=30_000)
        time.sleep(20)  # software WebGL: the viewer loads and draws
        image = shot(page, tmp_path / "before.png")
        box, _ = inside_walls(image)
        projectile = coloured(image[box], species_colour(1))
        assert projectile.sum() > 200, "the viewer drew no projectile"
        rows, columns = np.nonzero(projectile)
        # Its upper part (its velocity's label lies over the middle). On a loaded machine the software-drawn
        # viewer may pick what is under the pointer only after the click has come: then it is clicked again.
        story = page.get_by_text("collisions so far")
        for _ in range(3):
            click(page, box[1].start + float(np.median(columns)), box[0].start + float(np.quantile(rows, 0.2)))
            try:
                story.wait_for(timeout=40_000)
                break
            except PlaywrightTimeout:
                continue
        text = story.inner_text()
    assert "projectile" in text and "mass 25" in text


def printed_results(page, cell):
    """Run the notebook's cell number `cell`, which prints RESULTS and JSON, and return what it printed."""
    import json

    from .lab import run_cell

    run_cell(page, cell)
    printed = page.locator(".jp-OutputArea-output", has_text="RESULTS{")  # not the cell's source
    printed.wait_for(timeout=60_000)
    return json.loads(printed.inner_text().split("RESULTS", 1)[1])


# The two tests below act on a run while it goes on, through the page. On 2 cores the software-rendered
# viewer holds the browser's messages up for seconds to tens of seconds while a run streams, so when a
# click lands in the run varies from run to run: they make docs/figures' screenshots on demand
# (GASVIZ_FIGURES=docs/figures), and CI runs the same changes headless, through the methods and events
# the page calls, and the notebook in JupyterLab after a run (the test above).
ON_DEMAND = pytest.mark.skipif(
    not (BROWSER_READY and os.environ.get("GASVIZ_FIGURES")),
    reason="acts on a live run through the page, and makes docs/figures' notebook "
    "screenshots: set GASVIZ_FIGURES=docs/figures",
)


@pytest.mark.slow
@ON_DEMAND
def test_in_jupyterlab_a_click_in_the_crater_drops_a_projectile_above_it(tmp_path):
    """In JupyterLab in headless Chromium, as a user: the crater run, paused, a click in the box above
    the bed, resumed and stopped; then a disc picked (the panel tells its story); the screenshot into
    GASVIZ_FIGURES."""
    from gasviz.recording.picture import species_colour

    from .lab import button, click, notebook_page, shot
    from .test_viewer import coloured, inside_walls

    cells = [
        'from gasviz.explore import Explorer\ncrater = Explorer("crater", until_time=30.0, height=640)\ncrater',
        CRATER_RESULTS,
    ]
    figures = Path(os.environ["GASVIZ_FIGURES"])
    with notebook_page(tmp_path, cells, run=1, height=1900) as page:
        button(page, "Run").click()
        button(page, "Pause").click()
        time.sleep(12)  # software WebGL: the viewer draws the frame the run holds at
        image = shot(page, tmp_path / "paused.png")
        box, _ = inside_walls(image)
        (top, bottom), (left, right) = (box[0].start - 4, box[0].stop + 3), (box[1].start - 4, box[1].stop + 3)
        # A point high above the bed (the box is 1 x 1, the bed its lower half), a quarter of the way across.
        x, y = left + 0.27 * (right - left), bottom - 0.95 * (bottom - top)
        clicked = (x - left) / (right - left)  # in the box's coordinates
        click(page, x, y)
        button(page, "Resume").click()
        time.sleep(6)
        button(page, "Stop").click()
        page.get_by_text("stopped at").wait_for(timeout=120_000)
        time.sleep(12)
        image = shot(page, figures / "notebook-crater-click.png")
        assert coloured(image[box], species_colour(1)).sum() > 200, "the viewer drew no projectile"
        # A disc in the bed's corner (the brightest point there is a disc's centre; the bed boils as the
        # run goes on, and the projectile may lie there too).
        corner = image[box][-int(0.3 * image[box].shape[0]) :, -int(0.2 * image[box].shape[1]) :]
        row, column = np.unravel_index(np.argmax(np.linalg.norm(corner, axis=-1)), corner.shape[:2])
        click(page, float(box[1].stop - corner.shape[1] + column), float(box[0].stop - corner.shape[0] + row))
        page.get_by_text("collisions so far").wait_for(timeout=90_000)  # a loaded machine: tens of seconds
        story = page.get_by_text("collisions so far").inner_text()
        results = printed_results(page, 1)
    assert results["changes"] and results["changes"][0]["what"] == "add projectile: discs", results["status"]
    # The new projectile's recorded position at its first frame: above the clicked point.
    assert abs(results["first"][0] - clicked) < results["radius"] and results["first"][1] > 0.5
    assert "bed, mass 1," in story or "projectile, mass 25," in story


@pytest.mark.slow
@ON_DEMAND
def test_in_jupyterlab_a_heat_of_4_pressed_steps_the_energy_by_4(tmp_path):
    """An equilibrium run in JupyterLab heated by 4 with the panel's controls, then stopped: the energy
    flat, four times higher from the frame after the one the changes log names, then flat; its
    screenshot into GASVIZ_FIGURES."""
    from .lab import button, notebook_page

    cells = [
        "from gasviz.explore import Explorer\n"
        'gas = Explorer("equilibrium", n=4000, radius=0.0035, collisions_per_disc=40000.0, frames=500,\n'
        "               fields=False, collisions=False, height=640)\ngas",
        GAS_RESULTS,
    ]
    with notebook_page(tmp_path, cells, run=1, height=1500) as page:
        button(page, "Run").click()
        heat = button(page, "Heat")
        time.sleep(2)
        page.locator(".widget-hslider", has_text="heat factor").locator(".widget-readout").click()
        page.keyboard.press("Control+A")
        page.keyboard.type("4")
        page.keyboard.press("Enter")
        time.sleep(1)
        heat.click()
        time.sleep(5)
        button(page, "Stop").click()
        page.get_by_text("stopped at").wait_for(timeout=120_000)
        time.sleep(12)
        page.locator(".jp-Cell").nth(0).screenshot(path=str(Path(os.environ["GASVIZ_FIGURES"]) / "notebook-heat.png"))
        results = printed_results(page, 1)
    (heat,) = results["changes"]
    assert heat["what"] == "heat every disc: kinetic energy" and heat["to"] == pytest.approx(4 * heat["from"])
    # An elastic gas: its energy flat, then four times higher from the frame the log names, then flat.
    assert results["step"] == pytest.approx(4.0, rel=1e-9)
    assert results["before"] == pytest.approx(1.0, rel=1e-9) and results["after"] == pytest.approx(1.0, rel=1e-9)


def test_a_scene_file_is_explored_like_a_scene():
    app = explore.Explorer(ROOT / "examples" / "two-temperatures.toml", until_time=0.2)
    summary = app.run()
    assert summary["runs"][0]["simulated_time"] == pytest.approx(0.2)
    names = {app.select(0)["species"], app.select(app.runs[-1].parts[""].masses.size - 1)["species"]}
    assert len(names) == 2
    # Each group's physics and the file's [physics] have controls, showing the file's values.
    for name, value in (("hot_n", 400), ("hot_temperature", 4.0), ("cold_radius", 0.004), ("restitution", 1.0)):
        assert app.values()[name] == pytest.approx(value), name
    summary = app.run(hot_n=100, hot_temperature=8.0)
    hot = summary["runs"][0]["species"]["hot"]
    assert hot["discs"] == 100 and hot["start"]["temperature"] == pytest.approx(8.0, rel=0.3)


def test_a_scene_files_one_disc_is_picked_by_its_groups_name():
    app = explore.Explorer(ROOT / "examples" / "brownian.toml", until_time=0.05, gas_n=300)
    app.run()
    assert app.select("tracer")["disc"] == 0 and app.story()["species"] == "tracer"


def test_the_crater_scan_widget_adds_a_point_per_run():
    scan = explore.CraterScan(vary="mass-ratio", values=(4, 25), seeds=1, n=200)
    rows = scan.scan()
    assert [(r["mass_ratio"], r["seed"]) for r in rows] == [(4.0, 0), (25.0, 0)]
    assert scan.progress.value == scan.progress.max == 2 and scan.plot.value[:4] == b"\x89PNG"
    assert rows[1]["depth"] > rows[0]["depth"]  # a heavier projectile digs deeper


def test_a_value_beyond_a_sliders_ends_is_taken_not_clamped():
    app = explore.Explorer("crater", n=200)
    app.run(mass_ratio=2e5, until_time=0.02)
    assert app.current.scene.mass_ratio == 2e5 and app.values()["mass_ratio"] == pytest.approx(2e5)


def test_runs_side_by_side_each_tell_their_own_part():
    import rerun.notebook as rrn

    app = explore.Explorer("dissipation", n=400, radius=0.008, collisions_per_disc=3, xis=[1.0, 0.8])
    app.run()
    rid = app.current.recording_id
    app._on_event(
        rrn.SelectionChangeEvent(
            application_id="gasviz",
            recording_id=rid,
            segment_id=None,
            items=[rrn.EntitySelectionItem(entity_path="/xi_0.8/box/discs", instance_id=5)],
        )
    )
    assert app.picked == ("xi_0.8/", 5) and "of xi_0.8" in app.facts.value and "of xi_0.8" in app.frame_numbers.value
    elastic, inelastic = app.current.parts["xi_1/"], app.current.parts["xi_0.8/"]
    t = inelastic.times[-1]
    assert app.at_time(t)["energy/total"] == inelastic.scalars[-1]["energy/total"] < elastic.scalars[0]["energy/total"]
    with pytest.raises(ValueError, match="part must be one of"):
        app.select(5, "xi_0.5/")


def test_collisions_so_far_start_from_none_at_the_first_frame():
    app = explore.Explorer("equilibrium", n=400, radius=0.008, collisions_per_disc=4, frames=8)
    app.run()
    story = app.select(3)
    assert story["collisions"][0] == 0 and story["collisions"][-1] > 0 and len(story["time"]) == 9


def test_a_scene_files_stop_given_replaces_the_files():
    app = explore.Explorer(ROOT / "examples" / "crater.toml", until_time=0.02)
    assert app.values()["until_time"] == 0.02 and app.values()["energy_fraction"] is None
    app.controls["max_events"].value = "20000"
    assert app.values()["max_events"] == 20000


def test_a_failed_run_in_the_background_says_why():
    app = explore.Explorer("crater", n=200)
    app.controls["until_time"].value = "-1"
    app.button.click()  # as the user presses Run: the run goes on a thread of its own
    deadline = time.monotonic() + 30
    while "until" not in app.status.value and time.monotonic() < deadline:
        time.sleep(0.1)
    assert "until_time must be" in app.status.value and not app.button.disabled


def running(app, frames=1, timeout=120):
    """Start `app.run()` on a thread; return it once the run has shown `frames` frames."""
    import threading

    worker = threading.Thread(target=app.run)
    worker.start()
    deadline = time.monotonic() + timeout
    while (
        app._live is None
        or app.current is None
        or not app.current.parts
        or len(next(iter(app.current.parts.values())).times) < frames
    ):
        assert time.monotonic() < deadline and worker.is_alive()
        time.sleep(0.001)
    return worker


def test_a_live_crater_session_of_a_heat_a_restitution_and_a_click_replays_bit_for_bit(tmp_path):
    import json

    from typer.testing import CliRunner

    import sim
    from gasviz.cli.commands import app as command_line

    app = explore.Explorer("crater", n=400, seed=5, fps=400.0)
    with pytest.raises(RuntimeError, match="no run is going on"):
        app.change("restitution", 0.9)
    worker = running(app, frames=3)
    app.pause()  # the changes wait with the run, and are made when it goes on
    with pytest.raises(ValueError, match="the groups are 'bed', 'projectile'"):
        app.change("heat", {"factor": 2.0, "group": "heavy"})
    app.change("heat", {"factor": 4.0})  # a heat factor of 4: the kinetic energy steps by 4
    app.change("restitution", 0.6)
    what, table, _ = app.click(0.2, 0.1)  # a click anywhere in the box: a projectile above the point
    app.resume()
    worker.join()
    log = app.runs[-1]
    live = log.summary["runs"][0]
    heat, restitution, added = live["changes"]
    assert heat["to"] == pytest.approx(4.0 * heat["from"], rel=1e-12) and restitution["to"] == 0.6
    assert what == "add" and added["discs"] == [401] and live["discs"] == 402
    assert table["positions"][0][0] == 0.2 and table["mass"] == log.scene.mass_ratio
    # Its first frame after the click: straight above the clicked point, falling at the first one's speed.
    first = log.parts[""].positions[next(k for k, p in enumerate(log.parts[""].positions) if len(p) == 402)]
    assert first[401][0] == pytest.approx(0.2, abs=1e-6) and first[401][1] > log.scene.bed_depth
    (tmp_path / "session.toml").write_text(app.session())
    result = CliRunner().invoke(
        command_line,
        [
            "run",
            str(tmp_path / "session.toml"),
            "--no-save",
            "--summary",
            str(tmp_path / "replay.json"),
            "--final-state",
            str(tmp_path / "final.npz"),
        ],
    )
    assert result.exit_code == 0, result.output
    replay = json.loads((tmp_path / "replay.json").read_text())["runs"][0]
    assert replay["changes"] == live["changes"]  # the same times, the same values, to the last bit
    final = sim.Simulation.load(tmp_path / "final.npz")
    assert np.array_equal(final.positions, log.run.simulation.positions)
    assert np.array_equal(final.velocities, log.run.simulation.velocities)
    assert replay["pair_collisions"] == live["pair_collisions"]


def test_pause_holds_the_run_and_stop_ends_it_keeping_its_summary():
    app = explore.Explorer("equilibrium", n=3000, radius=0.004, collisions_per_disc=40.0, seed=3)
    assert all(w.disabled for w in app.live.widgets) and not app.controls["n"].disabled  # no run: the reverse
    worker = running(app, frames=2)
    app.pause()
    time.sleep(0.3)  # the frame under way ends, then the run holds
    held = len(app.current.parts[""].times)
    time.sleep(0.5)
    assert len(app.current.parts[""].times) == held and worker.is_alive()
    # During the run: the setup greyed out, the live controls on and showing the run's settings.
    assert app.controls["n"].disabled and app.quality.disabled and "A run is going on" in app.live.note.value
    assert not app.live.settings["restitution"].disabled and app.live.settings["restitution"].value == 1.0
    app.live.settings["restitution"].value = 0.7  # the slider asks for the change itself
    app.resume()
    while len(app.current.parts[""].times) < held + 3:
        time.sleep(0.001)
    app.stop()
    worker.join()
    summary = app.runs[-1].summary
    run = summary["runs"][0]
    assert summary["interrupted"]["run"] == "equilibrium" and run["stop_reason"] == "interrupted"
    assert run["collisions_per_disc"] < 40 and [c["to"] for c in run["changes"]] == [0.7]
    assert "stopped at t = " in app.status.value
    assert all(w.disabled for w in app.live.widgets) and not app.controls["n"].disabled
    with pytest.raises(RuntimeError, match="no run is going on"):
        app.stop()


def test_a_click_on_a_disc_in_a_gas_kicks_it_by_the_panels_factor():
    import rerun.notebook as rrn

    app = explore.Explorer("equilibrium", n=2000, radius=0.005, collisions_per_disc=20.0, seed=1)
    worker = running(app, frames=2)
    app.pause()
    app.live.kick_factor.value = 5.0
    event = rrn.SelectionChangeEvent(
        application_id="gasviz",
        recording_id=app.current.recording_id,
        segment_id=None,
        items=[rrn.EntitySelectionItem(entity_path="/box/discs", instance_id=17, position=[0.4, -0.6, 0.0])],
    )
    app._on_event(event)  # what the viewer sends on a click on disc 17
    assert app.picked == ("", 17)
    app.resume()
    worker.join()
    (kick,) = app.runs[-1].summary["runs"][0]["changes"]
    assert kick["what"] == "kick disc 17: speed" and kick["to"] == pytest.approx(5.0 * kick["from"], rel=1e-12)


def test_a_click_on_the_crater_box_background_drops_a_projectile_above_it():
    import rerun.notebook as rrn

    app = explore.Explorer("crater", **CRATER)
    worker = running(app, frames=2)
    app.pause()
    app._on_event(
        rrn.SelectionChangeEvent(
            application_id="gasviz",
            recording_id=app.current.recording_id,
            segment_id=None,
            items=[rrn.EntitySelectionItem(entity_path="/box/background", instance_id=None, position=[0.8, -0.9, 0.0])],
        )
    )
    app.resume()
    worker.join()
    (added,) = app.runs[-1].summary["runs"][0]["changes"]
    assert added["what"] == "add projectile: discs"
    (table,) = [c["given"] for c in app.runs[-1].made]
    radius = app.runs[-1].scene.radius * app.runs[-1].scene.radius_ratio
    assert table["positions"] == [[0.8, 0.9]] and table["radius"] == radius  # from the clicked point


def test_a_session_refuses_a_live_change_to_one_of_several_simulations():
    app = explore.Explorer("dissipation", n=2000, radius=0.004, collisions_per_disc=20, xis=[1.0, 0.8])
    worker = running(app)
    app.change("restitution", 0.5)
    worker.join()
    assert sum("changes" in run for run in app.runs[-1].summary["runs"]) == 1  # the one running then
    with pytest.raises(ValueError, match="runs 2 simulations, and a change made live acted on one of them"):
        app.session()


@pytest.mark.parametrize("name", ["equilibrium", "dissipation", "crater", "cooling", "atmosphere", "brazil-nut"])
def test_every_scene_takes_every_change_it_allows_live(name):
    """The live twin of test_changes' file test (the mixture is the equilibrium's code): each change asked
    for at a paused first frame is made there, and each Future gives what the summary lists."""
    from .test_changes import SMALL, every_change

    app = explore.Explorer(name, **SMALL[name])
    app.start(paused=True)  # held at its first frame: every change below is made there
    kinds, discs = every_change(app.current.scene)
    futures = [app.change(kind, value) for kind, value in kinds]
    app.resume()
    run = app.wait(timeout=120)["runs"][0]
    assert [future.result(timeout=0) for future in futures] == run["changes"]
    assert {c["time"] for c in run["changes"]} == {0.0} and "changes_not_made" not in run
    assert run["discs"] == discs + 1 - (0 if app.current.scene.no_removal else 1)


def test_a_live_run_stopped_writes_a_session_that_replays_to_where_it_stopped(tmp_path):
    import json

    from typer.testing import CliRunner

    import sim
    from gasviz.cli.commands import app as command_line

    app = explore.Explorer("crater", n=300, seed=4, until_time=3.0)
    app.start(paused=True)
    app.change("heat", {"factor": 2.0})
    app.resume()
    while len(app.current.parts[""].times) < 6:
        time.sleep(0.001)
    app.stop()
    stopped = app.wait(timeout=60)
    where = stopped["interrupted"]
    assert stopped["runs"][0]["stop_reason"] == "interrupted" and where["simulated_time"] < 3.0
    session = app.session()
    assert f"[stop]  # stopped at t = {where['simulated_time']!r}\nframe = {where['frame']}\n" in session
    (tmp_path / "session.toml").write_text(session)
    result = CliRunner().invoke(
        command_line,
        ["run", str(tmp_path / "session.toml"), "--no-save", "--summary", str(tmp_path / "replay.json")]
        + ["--final-state", str(tmp_path / "final.npz")],
    )
    assert result.exit_code == 0, result.output
    replay = json.loads((tmp_path / "replay.json").read_text())["runs"][0]
    assert replay["stop_reason"] == "stop_frame" and replay["simulated_time"] == where["simulated_time"]
    assert "stopped at the frame its session was stopped at" in result.output
    final, live = sim.Simulation.load(tmp_path / "final.npz"), app.runs[-1].run.simulation
    assert np.array_equal(final.positions, live.positions) and np.array_equal(final.velocities, live.velocities)


def test_a_live_change_the_run_refuses_is_a_future_that_says_why_and_the_summary_lists_it():
    app = explore.Explorer("crater", **CRATER)
    app.start(paused=True)
    on_a_disc = app.current.run.simulation.positions[0].tolist()
    refused = app.change("add", {"name": "projectile", "positions": [on_a_disc], "radius": 0.02, "velocity": [0, 0]})
    app.resume()
    summary = app.wait(timeout=60)
    with pytest.raises(ValueError, match="lies on a disc already there"):
        refused.result(timeout=0)
    (not_made,) = summary["runs"][0]["changes_not_made"]
    assert not_made["at"] == 0.0 and "lies on a disc already there" in not_made["why"]
    assert "lies on a disc" in app.live.status.value and "1 change not made" in app.status.value
