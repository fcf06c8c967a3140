"""The scenes, run small and headless through the `gasviz` command."""

import json
import shutil
import subprocess

import numpy as np
import pytest
from rerun.chunk import RrdReader
from typer.testing import CliRunner

from gasviz.cli.commands import app
from .helpers import run_of

runner = CliRunner()


def column(path, entity, component):
    """All logged rows of one component, in frame order."""
    store = RrdReader(str(path)).store()
    rows = []
    for chunk in store.stream().filter(content=entity, components=component, is_static=False):
        batch = chunk.to_record_batch()
        rows += list(zip(batch.column("frame").to_pylist(), batch.column(component).to_pylist()))
    return [value for _, value in sorted(rows, key=lambda r: r[0])]


def crater(tmp_path, *extra):
    save, summary = tmp_path / "crater.rrd", tmp_path / "crater.json"
    result = runner.invoke(app, ["crater", "--n", "400", "--save", str(save), "--summary", str(summary), *extra])
    assert result.exit_code == 0, result.output
    return save, json.loads(summary.read_text())


def test_crater_stops_at_a_tenth_of_the_energy_and_its_recording_matches_the_run(tmp_path):
    save, summary = crater(tmp_path)
    run = run_of(summary)
    assert run["stop_reason"] == "energy_fraction"
    assert 0.09 < run["energy"]["fraction"] <= 0.1
    assert run["crater"]["size"] > 50 and run["crater"]["depth"] > 0 and run["crater"]["area"] > 0
    assert run["tc_elastic"] > 0 and run["species"]["bed"]["discs"] == 400
    if shutil.which("rerun"):
        verify = subprocess.run(["rerun", "rrd", "verify", str(save)], capture_output=True, text=True)
        assert verify.returncode == 0, verify.stderr
    paths = RrdReader(str(save)).store().schema().entity_paths()
    for entity in (
        "/box/walls",
        "/box/discs",
        "/box/collisions",
        "/energy/total",
        "/energy/bed",
        "/speed/bed",
        "/crater/displaced",
    ):
        assert entity in paths
    energy = column(save, "/energy/total", "Scalars:scalars")
    assert len(energy) == summary["frames"]
    assert energy[0][0] == pytest.approx(run["energy"]["initial"], rel=1e-12)
    assert energy[-1][0] == pytest.approx(run["energy"]["final"], rel=1e-12)
    bars = column(save, "/speed/bed", "BarChart:values")
    assert len(bars) == summary["frames"] and all(sum(b[0]["buffer"]) <= 400 for b in bars)
    assert sum(bars[-1][0]["buffer"]) > 50  # every moving bed disc in a bin; those at rest left out


def test_the_same_seed_gives_the_same_recording_content(tmp_path):
    a_dir, b_dir = tmp_path / "a", tmp_path / "b"
    a_dir.mkdir()
    b_dir.mkdir()
    a, sa = crater(a_dir)
    b, sb = crater(b_dir)
    assert run_of(sa)["pair_collisions"] == run_of(sb)["pair_collisions"]
    assert run_of(sa)["crater"] == run_of(sb)["crater"]
    for entity, component in (("/box/discs", "Points2D:positions"), ("/energy/total", "Scalars:scalars")):
        assert column(a, entity, component) == column(b, entity, component)


def test_mixture_reaches_equal_kT(tmp_path):
    summary = tmp_path / "mixture.json"
    result = runner.invoke(
        app,
        [
            "mixture",
            "--n",
            "2000",
            "--radius",
            "0.004",
            "--collisions-per-disc",
            "40",
            "--no-save",
            "--summary",
            str(summary),
        ],
    )
    assert result.exit_code == 0, result.output
    s = run_of(json.loads(summary.read_text()))
    assert s["temperature_ratio"] == pytest.approx(1.0, abs=0.1)
    light, heavy = s["species"]["light"]["end"], s["species"]["heavy"]["end"]
    assert light["mean_speed"] / heavy["mean_speed"] == pytest.approx(2.0, rel=0.08)
    assert s["theory"]["heavy"]["mean_kinetic_energy"] == s["kT"]


def test_equilibrium_records_its_distance_from_maxwell_and_an_energy_drift_at_round_off(tmp_path):
    save = tmp_path / "eq.rrd"
    result = runner.invoke(
        app, ["equilibrium", "--n", "2000", "--radius", "0.004", "--collisions-per-disc", "30", "--save", str(save)]
    )
    assert result.exit_code == 0, result.output
    ks = np.array(column(save, "/quality/maxwell_ks/discs", "Scalars:scalars")).ravel()
    assert ks[0] > 0.3 and ks[-1] < 0.05  # a delta at the start, Maxwell at the end
    drift = np.array(column(save, "/quality/energy_drift", "Scalars:scalars")).ravel()
    assert len(drift) > 10 and np.abs(drift).max() < 1e-13


@pytest.mark.parametrize(
    "args, option",
    [
        (["crater", "--xi", "1.5"], "--xi"),
        (["crater", "--speed", "-1"], "--speed"),
        (["crater", "--energy-fraction", "1"], "--energy-fraction"),
        (["crater", "--packing", "0.7"], "--packing"),
        (["equilibrium", "--n", "1"], "--n"),
        (["mixture", "--mass-ratio", "0"], "--mass-ratio"),
    ],
)
def test_bad_options_fail_cleanly_naming_the_option(args, option):
    result = runner.invoke(app, args + ["--no-save"])
    assert result.exit_code == 2
    assert option in result.output and "Traceback" not in result.output


def test_impossible_scene_fails_with_a_one_line_error(tmp_path):
    result = runner.invoke(app, ["crater", "--radius-ratio", "40", "--no-save"])
    assert result.exit_code == 2
    assert "does not fit" in result.output and "Traceback" not in result.output


def test_speed_histograms_log_counts_per_frame_and_no_static_values(tmp_path):
    save, _ = crater(tmp_path)
    store = RrdReader(str(save)).store()
    static = [c.to_record_batch().schema.names for c in store.stream().filter(content="/speed/bed", is_static=True)]
    assert all("BarChart:values" not in names for names in static)  # static values would hide the counts
    assert column(save, "/speed/bed", "BarChart:abscissa")  # the bins, logged as they move
    assert "/speed/projectile" not in store.schema().entity_paths()  # one disc makes no histogram


def test_dissipation_runs_each_xi_in_its_own_subtree_and_breaks_equipartition(tmp_path):
    save, summary = tmp_path / "d.rrd", tmp_path / "d.json"
    result = runner.invoke(
        app,
        [
            "dissipation",
            "--n",
            "1000",
            "--collisions-per-disc",
            "8",
            "--xi",
            "1",
            "--xi",
            "0.8",
            "--save",
            str(save),
            "--summary",
            str(summary),
        ],
    )
    assert result.exit_code == 0, result.output
    data = json.loads(summary.read_text())
    elastic, lossy = run_of(data, "xi_1"), run_of(data, "xi_0.8")
    assert elastic["energy"]["fraction"] == pytest.approx(1.0, rel=1e-12)
    assert lossy["energy"]["fraction"] < 0.5
    # Inelastic collisions leave the heavy discs hotter than the light ones.
    assert lossy["temperature_ratio"] > elastic["temperature_ratio"] + 0.1
    paths = RrdReader(str(save)).store().schema().entity_paths()
    for prefix in ("/xi_1", "/xi_0.8"):
        assert f"{prefix}/box/discs" in paths and f"{prefix}/energy/heavy" in paths
    # The energies at every frame, the boxes at every 5th (frames 0, 5, ...) and
    # at the last; the temperature ratio starts at 4 x the light discs' (all
    # start at one speed) and ends where the summary says.
    frames = lossy["frames"]
    assert len(column(save, "/xi_0.8/energy/total", "Scalars:scalars")) == frames
    assert len(column(save, "/xi_0.8/box/discs", "Points2D:positions")) == -(-frames // 5) + ((frames - 1) % 5 > 0)
    ratio = column(save, "/xi_0.8/temperature/heavy_over_light", "Scalars:scalars")
    assert ratio[0][0] == pytest.approx(4.0) and ratio[-1][0] == pytest.approx(lossy["temperature_ratio"])


def test_box_every_thins_the_snapshots_but_not_the_scalars_and_keeps_the_end(tmp_path):
    from gasviz.recording.record import Recorder
    from gasviz.scenes import CraterScene, run_scene

    save, summary = crater(tmp_path, "--box-every", "3")
    frames = summary["frames"]
    assert summary["recording"]["box_every"] == 3
    assert len(column(save, "/box/discs", "Points2D:positions")) == -(-frames // 3) + ((frames - 1) % 3 > 0)
    assert len(column(save, "/energy/total", "Scalars:scalars")) == frames
    # The final crater is in the recording whatever the frame count.
    seen = []
    run_scene(
        CraterScene(n=400, box_every=7),
        Recorder(tmp_path / "again.rrd"),
        observer=lambda frame, run, prefix: seen.append(frame.positions),
    )
    last = np.array(column(tmp_path / "again.rrd", "/box/discs", "Points2D:positions")[-1])
    assert np.allclose(last, seen[-1], rtol=0, atol=1e-6)


def test_recorded_positions_are_the_engines(tmp_path):
    from gasviz.recording.record import Recorder
    from gasviz.scenes import CraterScene, run_scene

    seen = []
    summary = run_scene(
        CraterScene(n=300),
        Recorder(tmp_path / "c.rrd"),
        observer=lambda frame, run, prefix: seen.append(frame.positions),
    )
    recorded = column(tmp_path / "c.rrd", "/box/discs", "Points2D:positions")
    assert len(recorded) == summary["frames"] == len(seen)
    assert np.allclose(np.array(recorded[-1]), seen[-1], rtol=0, atol=1e-6)  # stored as float32


def test_spawn_without_a_display_says_so_and_keeps_saving(tmp_path, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    save = tmp_path / "c.rrd"
    result = runner.invoke(app, ["crater", "--n", "200", "--spawn", "--save", str(save)])
    assert result.exit_code == 0, result.output
    assert "No display" in result.output and save.exists()


def test_spawn_with_a_display_streams_to_the_viewer_and_still_saves_everything(tmp_path, monkeypatch):
    """This machine has no screen, so a headless rerun gRPC server stands in for
    the viewer that `--spawn` would start; the recording must not lose a frame."""
    import os
    import signal
    import socket
    import sys
    import time

    from gasviz.recording import record

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    # In a process group of its own: `python -m rerun` starts the server binary as a child, and ending
    # the group ends both (killing the wrapper alone left the server running).
    server = subprocess.Popen(
        [sys.executable, "-m", "rerun", "--serve-grpc", "--bind", "127.0.0.1", "--port", str(port)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,
    )
    try:
        deadline = time.monotonic() + 20
        while socket.socket().connect_ex(("127.0.0.1", port)) != 0:
            assert time.monotonic() < deadline and server.poll() is None, "the gRPC server did not start"
            time.sleep(0.05)
        monkeypatch.setenv("DISPLAY", ":99")
        monkeypatch.setattr(record, "launch_viewer", lambda: f"rerun+http://127.0.0.1:{port}/proxy")
        (tmp_path / "live").mkdir()
        live, live_summary = crater(tmp_path / "live", "--spawn")
        assert server.poll() is None  # the run streamed to the server without bringing it down
    finally:
        os.killpg(server.pid, signal.SIGKILL)
        server.wait()
    saved, _ = crater(tmp_path)
    assert len(column(live, "/box/discs", "Points2D:positions")) == live_summary["frames"]
    for entity, component in (("/box/discs", "Points2D:positions"), ("/energy/total", "Scalars:scalars")):
        assert column(live, entity, component) == column(saved, entity, component)


def test_view_without_a_display_points_to_the_web_viewer(tmp_path, monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    save, _ = crater(tmp_path)
    result = runner.invoke(app, ["view", str(save)])
    assert result.exit_code == 2 and "--web" in result.output


KILLED_RUN = """
import os, sys
from gasviz.recording import record
from gasviz.recording.record import Recorder
from gasviz.scenes import CraterScene, running

record.PIPELINE_DEPTHS = (8, 8)  # as a large run's: 8 frames may wait for the recorder's thread

class Dies(Recorder):
    def frame(self, *args, **kwargs):
        super().frame(*args, **kwargs)
        if self.frames == 25:
            os._exit(9)  # as a hard kill: no flush, no footer

running.run_scene(CraterScene(n=300), Dies(sys.argv[1], flush_seconds=0.0))
"""


def test_a_killed_run_leaves_its_target_as_it_was_and_a_readable_partial_recording(tmp_path):
    import sys
    import warnings

    target = tmp_path / "killed.rrd"
    target.write_text("an earlier recording")
    done = subprocess.run([sys.executable, "-c", KILLED_RUN, str(target)], capture_output=True, text=True)
    assert done.returncode == 9, done.stderr
    assert target.read_text() == "an earlier recording"
    (save,) = tmp_path.glob("killed.partial-*.rrd")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # "no footer": expected after a kill
        store = RrdReader(str(save)).stream().collect()
    frames = sum(
        c.to_record_batch().num_rows
        for c in store.stream().filter(content="/box/discs", components="Points2D:positions", is_static=False)
    )
    # Everything up to the last flush (here after every frame the recorder's thread logged), which is
    # at most the pipeline's depth (8) behind the 25 frames handed over.
    assert frames >= 25 - 8 - 1


def test_an_interrupted_run_still_closes_its_recording(tmp_path):
    from gasviz.recording.record import Recorder
    from gasviz.scenes import CraterScene, run_scene

    def interrupt_at_30(frame, run, prefix):
        if frame.index == 30:
            raise KeyboardInterrupt

    save = tmp_path / "c.rrd"
    with pytest.raises(KeyboardInterrupt):
        run_scene(CraterScene(n=300), Recorder(save), observer=interrupt_at_30)
    if shutil.which("rerun"):
        assert subprocess.run(["rerun", "rrd", "verify", str(save)], capture_output=True).returncode == 0
    assert len(column(save, "/box/discs", "Points2D:positions")) == 30  # frames 0-29 were logged


def listening(port):
    """Local addresses listening on `port` (IPv4 and IPv6), read from /proc/net."""
    found = []
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        with open(table) as f:
            for line in f.readlines()[1:]:
                local, state = line.split()[1], line.split()[3]
                address, hex_port = local.rsplit(":", 1)
                if state == "0A" and int(hex_port, 16) == port:  # 0A: LISTEN
                    found.append(address)
    return found


def test_view_web_serves_on_loopback_only_and_ends_its_server(tmp_path):
    import signal
    import sys
    import time
    import urllib.request

    from gasviz.recording.webview import free_port

    save, _ = crater(tmp_path)
    web, grpc = free_port(), free_port()
    view = subprocess.Popen(
        [sys.executable, "-m", "gasviz", "view", str(save), "--web", "--port", str(web), "--grpc-port", str(grpc)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        url = view.stdout.readline().strip()
        assert url.startswith(f"http://127.0.0.1:{web}/?url=") and f"127.0.0.1%3A{grpc}" in url
        with urllib.request.urlopen(f"http://127.0.0.1:{web}/", timeout=10) as page:
            assert page.status == 200
        for port in (web, grpc):  # 127.0.0.1 only: 0100007F in /proc/net/tcp
            assert listening(port) and all(address == "0100007F" for address in listening(port)), listening(port)
    finally:
        view.send_signal(signal.SIGTERM)
        assert view.wait(timeout=20) == 0
    deadline = time.monotonic() + 10
    while listening(web) or listening(grpc):  # the server's own process ended with it
        assert time.monotonic() < deadline, "the viewer's server outlived `gasviz view --web`"
        time.sleep(0.1)
    assert "Stopped" in view.stderr.read()
