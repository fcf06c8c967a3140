"""What the recordings show, read back from the files: the box drawn with y up,
one colour per species everywhere, the recording's own description, the
Maxwell law beside each histogram, fields, collisions and tracked discs."""

import json
import sys

import numpy as np
import pytest
from rerun.chunk import RrdReader
from typer.testing import CliRunner

from gasviz.recording import picture
from gasviz.cli.commands import app
from gasviz.scenes import SCENES
from .helpers import run_of

runner = CliRunner()

SMALL = {
    "equilibrium": ["--n", "2000", "--radius", "0.004", "--collisions-per-disc", "20"],
    "mixture": ["--n", "2000", "--radius", "0.004", "--collisions-per-disc", "20"],
    "dissipation": ["--n", "1000", "--collisions-per-disc", "8", "--xi", "1", "--xi", "0.8"],
    "crater": ["--n", "400"],
}
PARTS = {"dissipation": ["xi_1/", "xi_0.8/"]}


def record(directory, scene, *extra):
    save, summary = directory / f"{scene}.rrd", directory / f"{scene}.json"
    args = [scene, *SMALL[scene], "--save", str(save), "--summary", str(summary), *extra]
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(sys, "argv", ["gasviz", *args])  # as the command line would have it
        result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    return save, json.loads(summary.read_text())


@pytest.fixture(scope="module")
def recordings(tmp_path_factory):
    """Every scene recorded once at its defaults, small."""
    directory = tmp_path_factory.mktemp("recordings")
    return {scene: record(directory, scene) for scene in SMALL}


class Recording:
    def __init__(self, path):
        self.store = RrdReader(str(path)).store()
        self.entities = set(self.store.schema().entity_paths())

    def rows(self, entity, component):
        """(frame, value) of every logged row of one component, in frame order."""
        out = []
        for chunk in self.store.stream().filter(content=entity, components=component, is_static=False):
            batch = chunk.to_record_batch()
            out += zip(batch.column("frame").to_pylist(), batch.column(component).to_pylist())
        return sorted(out, key=lambda row: row[0])

    def static(self, entity, component):
        for chunk in self.store.stream().filter(content=entity, components=component, is_static=True):
            return chunk.to_record_batch().column(component).to_pylist()[0]
        return None

    def properties(self, name):
        for chunk in self.store.stream().filter(content=f"/__properties/{name}", is_static=True):
            batch = chunk.to_record_batch()
            values = {k: batch.column(k).to_pylist()[0] for k in batch.schema.names if "RowId" not in k}
            return {k: v[0] if len(v) == 1 else v for k, v in values.items()}
        return None

    def content(self):
        """Every logged value of every entity and component, static or on the
        `frame` and `sim_time` timelines; wall-clock columns left out."""
        wall_clock = {"rerun.controls.RowId", "log_time", "RecordingInfo:start_time", "date"}
        out = {}
        for chunk in self.store.stream():
            batch = chunk.to_record_batch()
            times = [name for name in batch.schema.names if name in chunk.timeline_names and name not in wall_clock]
            keys = list(zip(*(batch.column(t).cast("int64").to_pylist() for t in times)))
            for name in batch.schema.names:
                if name not in wall_clock and name not in chunk.timeline_names:
                    values = batch.column(name).to_pylist()
                    out.setdefault((chunk.entity_path, chunk.is_static, name), []).extend(
                        zip(keys or [()] * len(values), map(repr, values))
                    )
        return {key: sorted(rows) for key, rows in out.items()}


def packed(rgb):
    return int(picture.packed(rgb))


@pytest.mark.parametrize("scene", ["dissipation", "crater"])
def test_the_same_seed_and_options_record_the_same_content(tmp_path, scene):
    first = tmp_path / "first.rrd"
    record(tmp_path, scene)[0].rename(first)
    again = Recording(record(tmp_path, scene)[0]).content()
    content = Recording(first).content()
    assert content.keys() == again.keys() and len(content) > 40
    assert [key for key in content if content[key] != again[key]] == []
    assert any(key[0] == "/__properties/run" for key in content)  # the properties are compared too


@pytest.mark.parametrize("scene", SMALL)
def test_every_box_is_drawn_with_y_up_in_the_physics_coordinates(recordings, scene):
    path, summary = recordings[scene]
    rec = Recording(path)
    for prefix in PARTS.get(scene, [""]):
        assert rec.static(f"/{prefix}box", "Transform3D:scale") == [[1.0, -1.0, 1.0]]
        walls = rec.static(f"/{prefix}box/walls", "LineStrips2D:strips")[0]
        assert [0.0, 0.0] in walls and [1.0, 1.0] in walls  # the box itself in its own coordinates
    if scene == "crater":  # the positions are the engine's: the projectile starts above the bed
        first = np.array(rec.rows("/box/discs", "Points2D:positions")[0][1])
        assert first[-1, 1] == pytest.approx(0.75) and first[:-1, 1].max() < 0.5


@pytest.mark.parametrize("scene", SMALL)
def test_each_species_has_one_colour_in_discs_series_and_histograms(recordings, scene):
    path, summary = recordings[scene]
    rec = Recording(path)
    context = {c["class_id"]: c["class_description"]["info"] for c in rec.static("/", "AnnotationContext:context")[0]}
    for prefix in PARTS.get(scene, [""]):
        for label, info in context.items():
            name, colour = info["label"], packed(picture.species_colour(label))
            assert info["color"] == colour
            assert rec.static(f"/{prefix}energy/{name}", "SeriesLines:colors") == [colour]
            if f"/{prefix}speed/{name}" in rec.entities:
                assert rec.static(f"/{prefix}speed/{name}", "BarChart:color") == [colour]
                if f"/{prefix}speed/{name}/maxwell" in rec.entities:
                    law = rec.static(f"/{prefix}speed/{name}/maxwell", "BarChart:color")
                    assert law == [packed(picture.LAW_COLOUR)]
        assert rec.static(f"/{prefix}energy/total", "SeriesLines:colors") == [packed(picture.TOTAL_COLOUR)]


@pytest.mark.parametrize("scene", SMALL)
def test_recordings_describe_themselves(recordings, scene):
    path, summary = recordings[scene]
    rec = Recording(path)
    described = rec.properties("scene")
    assert described["name"] == scene
    for key, value in summary["parameters"].items():
        if value is not None:
            assert described[key] == (pytest.approx(value) if isinstance(value, float) else value), key
    run = rec.properties("run")
    assert run["quality"] == "standard" and run["gasviz"] and run["date"].startswith("20")
    assert run["command"].startswith(f"gasviz {scene}")
    for chunk in rec.store.stream().filter(content="/__properties", is_static=True):
        batch = chunk.to_record_batch()
        if "RecordingInfo:name" in batch.schema.names:
            assert batch.column("RecordingInfo:name").to_pylist()[0][0] == f"{scene} · seed 0 · standard"


@pytest.mark.parametrize("scene", ["equilibrium", "mixture"])
def test_the_law_beside_each_histogram_is_maxwell_at_the_runs_kT(recordings, scene):
    path, summary = recordings[scene]
    rec = Recording(path)
    run = run_of(summary)
    kT = run["energy"]["initial"] / run["discs"]
    masses = {"discs": 10.0, "light": 10.0, "heavy": 40.0}
    for name, species in run["species"].items():
        laws = rec.rows(f"/speed/{name}/maxwell", "BarChart:values")
        assert len(laws) == 1  # elastic: the temperature never moves, nor the law
        law = np.array(laws[0][1][0]["buffer"])
        top = picture.speed_top(masses[name], kT)
        assert np.allclose(law, picture.maxwell_counts(species["discs"], masses[name], kT, top))
        # Relaxed: the last histogram within the noise of the law.
        last = np.array(rec.rows(f"/speed/{name}", "BarChart:values")[-1][1][0]["buffer"])
        assert last.sum() == species["discs"]
        assert np.abs(last - law).sum() < 0.25 * species["discs"]


def test_a_cooling_gas_is_drawn_beside_the_law_at_each_species_temperature(recordings):
    path, summary = recordings["dissipation"]
    rec = Recording(path)
    lossy = run_of(summary, "xi_0.8")
    laws = rec.rows("/xi_0.8/speed/heavy/maxwell", "BarChart:values")
    snapshots = rec.rows("/xi_0.8/speed/heavy", "BarChart:values")
    assert len(laws) == len(snapshots) > 10  # the law follows the cooling at every snapshot
    # The bins follow it in steps of at least BIN_STEP of their range.
    bins = rec.rows("/xi_0.8/speed/heavy", "BarChart:abscissa")
    tops = np.array([row[1][0]["buffer"][-1] for row in bins]) * picture.BINS / (picture.BINS - 1)
    assert 3 < len(bins) < len(snapshots) and tops[-1] < 0.6 * tops[0]
    assert np.all(np.abs(np.diff(tops)) > picture.BIN_STEP * tops[:-1])
    # At the end they span 3 rms speeds of the heavy discs at their own temperature, to within a step,
    # and the last law is the one at that temperature on those bins.
    kT = lossy["species"]["heavy"]["end"]["mean_kinetic_energy"]
    assert tops[-1] == pytest.approx(picture.speed_top(4.0, kT), rel=picture.BIN_STEP)
    n = lossy["species"]["heavy"]["discs"]
    assert np.allclose(laws[-1][1][0]["buffer"], picture.maxwell_counts(n, 4.0, kT, tops[-1]))
    assert "/xi_1/speed/heavy/maxwell" in rec.entities


def test_the_craters_bed_histogram_fits_the_moving_discs_and_has_no_law(recordings):
    path, summary = recordings["crater"]
    rec = Recording(path)
    assert "/speed/bed/maxwell" not in rec.entities
    bars = [np.array(row[1][0]["buffer"]) for row in rec.rows("/speed/bed", "BarChart:values")]
    moving = [b for b in bars if b.sum() > 50]
    assert moving and all(b[0] < 0.5 * b.sum() for b in moving)  # not everything in the first bin
    assert all(b[-1] < 0.1 * b.sum() for b in moving)  # and few beyond the range


def colour_levels(colours):
    """Where on the disc colormap each packed colour lies, from 0 to 1."""
    viridis = picture.colormap(picture.DISC_COLORMAP)
    level = {int(c): k / (viridis.levels - 1) for k, c in enumerate(viridis.table)}
    return np.array([level[int(c)] for c in colours])


def test_gases_are_coloured_by_speed_and_the_crater_by_displacement(recordings):
    rec = Recording(recordings["equilibrium"][0])
    colours = rec.rows("/box/discs", "Points2D:colors")
    assert len(set(colours[0][1])) == 1  # every disc starts at v0: one colour
    assert len(set(colours[-1][1])) > 50  # Maxwell: many
    rec = Recording(recordings["crater"][0])
    colours = rec.rows("/box/discs", "Points2D:colors")
    start, end = np.array(colours[0][1]), np.array(colours[-1][1])
    projectile = packed(picture.species_colour(1))
    assert start[-1] == end[-1] == projectile  # the tracked projectile keeps its species' colour
    viridis = picture.colormap(picture.DISC_COLORMAP)
    assert set(start[:-1]) == {int(viridis.table[0])}  # nothing has moved yet
    assert (end[:-1] == int(viridis.table[-1])).sum() > 10  # the crater: moved 10 radii or more


@pytest.mark.parametrize("scene", SMALL)
def test_every_scene_records_its_collisions(recordings, scene):
    path, summary = recordings[scene]
    rec = Recording(path)
    prefix = PARTS.get(scene, [""])[-1]
    points = rec.rows(f"/{prefix}box/collisions", "Points2D:positions")
    discs = rec.rows(f"/{prefix}box/discs", "Points2D:positions")
    assert len(points) == len(discs) and sum(len(p) for _, p in points) > 0
    if scene != "crater":
        assert f"/{prefix}box/fields/collisions" in rec.entities


def test_a_frame_draws_at_most_so_many_collisions_spread_over_all_of_them(tmp_path, monkeypatch):
    import sim
    from gasviz.recording import record as recording
    from gasviz.scenes import CraterScene, run_scene

    monkeypatch.setattr(recording, "COLLISION_POINTS", 40)
    made = []
    run_scene(
        CraterScene(n=300),
        recording.Recorder(tmp_path / "c.rrd"),
        observer=lambda frame, run, prefix: made.append(frame.events.point[frame.events.kind == sim.Events.PAIR]),
    )
    drawn = [np.asarray(p) for _, p in Recording(tmp_path / "c.rrd").rows("/box/collisions", "Points2D:positions")]
    assert len(drawn) == len(made) and max(len(m) for m in made) > 400
    for points, all_of_them in zip(drawn, made):
        step = max(1, -(-len(all_of_them) // 40))  # every step-th: at most 40, from first to last
        assert len(points) <= 40 and np.allclose(points.reshape(-1, 2), all_of_them[::step], atol=1e-6)


@pytest.mark.parametrize("scene", ["equilibrium", "dissipation"])
def test_gas_scenes_record_fields_as_images_over_the_box(recordings, scene):
    path, summary = recordings[scene]
    rec = Recording(path)
    prefix = PARTS.get(scene, [""])[-1]
    n = run_of(summary, prefix.strip("/") or scene)["discs"]
    rows, cols = picture.FieldGrid((1.0, 1.0), n).shape
    for name in SCENES[scene].fields_drawn:
        images = rec.rows(f"/{prefix}box/fields/{name}", "Image:buffer")
        assert len(images) == len(rec.rows(f"/{prefix}box/discs", "Points2D:positions"))
        assert all(len(image[0]) == rows * cols * 4 for _, image in images)
        scale = rec.static(f"/{prefix}box/fields/{name}", "Transform3D:scale")[0]
        assert scale[0] * cols == pytest.approx(1.0) and scale[1] * rows == pytest.approx(1.0)


def test_the_projectile_leaves_a_path_and_shows_its_velocity(recordings):
    path, summary = recordings["crater"]
    rec = Recording(path)
    paths = rec.rows("/box/projectile/path", "LineStrips2D:strips")
    assert len(paths) == summary["frames"]
    first, last = np.array(paths[0][1][0]), np.array(paths[-1][1][0])
    assert len(first) == 1 and len(last) == summary["frames"]
    assert first[0] == pytest.approx([0.5, 0.75])
    assert np.all(np.diff(last[:10, 1]) < 0)  # falling
    arrows = rec.rows("/box/projectile/velocity", "Arrows2D:vectors")
    assert arrows[0][1][0][1] < 0 and arrows[0][1][0][0] == 0.0  # straight down


def test_drawing_options_choose_what_the_box_shows(tmp_path):
    path, _ = record(tmp_path, "crater", "--color", "species", "--fields", "--no-collisions")
    rec = Recording(path)
    assert not rec.rows("/box/discs", "Points2D:colors")  # species: the annotation's colours
    assert "/box/collisions" not in rec.entities and "/box/fields/collisions" not in rec.entities
    assert {"/box/fields/density", "/box/fields/energy"} <= rec.entities
    run = rec.properties("run")
    assert run["disc_colors"] == "species" and run["collision_points"] == "not drawn"


def test_a_bad_color_is_a_one_line_error():
    result = runner.invoke(app, ["crater", "--color", "rainbow", "--no-save"])
    assert result.exit_code == 2 and "--color" in result.output and "Traceback" not in result.output


@pytest.mark.parametrize("dtype", [np.int64, np.float64])
def test_histograms_built_with_pyarrow_are_rerun_s_own_tensors(dtype):
    import rerun as rr

    from gasviz.recording.columns import Tensors

    tensors = Tensors(dtype, rr.BarChart.descriptor_values())
    for values in (np.arange(1), np.random.default_rng(0).integers(0, 1000, picture.BINS)):
        ours = tensors(values)
        theirs = rr.components.TensorDataBatch(values.astype(dtype)).described(rr.BarChart.descriptor_values())
        assert ours.component_descriptor() == theirs.component_descriptor()
        assert ours.as_arrow_array().equals(theirs.as_arrow_array())


def test_the_speed_colours_follow_a_cooling_gas_each_species_on_its_own_scale(recordings):
    path, summary = recordings["dissipation"]
    rec = Recording(path)
    lossy = run_of(summary, "xi_0.8")
    assert lossy["energy"]["fraction"] < 0.2  # cooled to under a fifth: a scale fixed at the start would be dark
    last = colour_levels(rec.rows("/xi_0.8/box/discs", "Points2D:colors")[-1][1])
    labels = np.arange(len(last)) % 2  # the mixture: light and heavy discs in turn
    for species in (0, 1):
        # Speeds over 3 rms speeds of their species: a Maxwellian's median is at 0.83 / 3 of the scale.
        assert 0.15 < np.median(last[labels == species]) < 0.45
        assert (last[labels == species] > 0.5).mean() > 0.03  # and the fast tail reaches the bright end
    legend = rec.static("/xi_0.8/box/legend/labels", "Points2D:labels")
    assert "speed / rms now" in legend  # each species's rms speed at that frame
