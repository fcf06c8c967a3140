"""Streaming a scene to a rerun recording (.rrd), one frame at a time.

Entity paths:
- box/walls          the box outline (static)
- box/discs          disc positions per frame; radii and species (class ids) static
- box/collisions     contact points of the pair collisions since the previous frame
- energy/total, energy/<species>   kinetic energy (Scalars)
- speed/<species>    speed histogram (BarChart), running; fixed bins, the last one open-ended
- quality/..., crater/..., collisions_per_disc   the scene's own numbers
A scene made of several simulations (dissipation) logs each under its own
prefix, e.g. `xi_0.8/box/discs`.
Timelines: `sim_time` (simulated time, as a duration in seconds) and `frame`.
Per-disc constants and the histogram bins are logged once, statically; the
scalars go in columns when the stream is flushed, every `flush_seconds` of
wall time (a flush waits for the file: 3-4 ms each).
"""

import hashlib
import json
import time

import numpy as np
import pyarrow as pa
import rerun as rr
import rerun.blueprint as rrb
from rerun._baseclasses import DescribedComponentBatch

import sim

# Species colours: light blue bed or gas, orange second species / projectile.
COLOURS = [(80, 150, 230), (240, 140, 40), (90, 200, 120), (200, 80, 160)]
FLUSH_SECONDS = 0.5  # wall time between flushes: a live viewer updates twice a second; a killed run keeps all but these
BINS = 40
MIN_HISTOGRAM = 10  # discs of a species below which it gets no speed histogram


class _Arrow:
    """A component batch that is already an Arrow array."""

    def __init__(self, array):
        self.array = array

    def as_arrow_array(self):
        return self.array


class BarValues:
    """BarChart values for fixed-length integer histograms, built straight as
    Arrow arrays: rerun 0.41's Python conversion of a BarChart costs 0.4-0.5 ms,
    this 0.1 ms. The layout (shape, names, and which variant of the buffer
    union holds int64 lists) is taken from a BarChart that rerun itself built,
    so only the numbers change."""

    def __init__(self, bins):
        template = next(iter(rr.BarChart.from_fields(values=np.zeros(bins, np.int64)).as_component_batches()))
        self.descriptor = template.component_descriptor()
        array = template.as_arrow_array()
        self.fields = list(array.type)
        self.shape = array.field("shape")
        self.names = array.field("names")
        self.union = array.type.field("buffer").type
        self.slot = next(k for k in range(self.union.num_fields) if self.union.field(k).name == "I64")
        self.children = [pa.array([], type=self.union.field(k).type) for k in range(self.union.num_fields)]
        self.type_ids = pa.array([self.union.type_codes[self.slot]], pa.int8()).buffers()[1]
        self.offsets = pa.array([0], pa.int32()).buffers()[1]
        self.list_offsets = pa.array([0, bins], pa.int32())

    def __call__(self, counts):
        children = list(self.children)
        children[self.slot] = pa.ListArray.from_arrays(self.list_offsets, pa.array(counts, pa.int64()),
                                                       type=self.union.field(self.slot).type)
        buffer = pa.Array.from_buffers(self.union, 1, [None, self.type_ids, self.offsets], children=children)
        values = pa.StructArray.from_arrays([self.shape, self.names, buffer], fields=self.fields)
        return [DescribedComponentBatch(_Arrow(values), self.descriptor)]


VIEWER_PORT = 9876  # rerun's default


def launch_viewer(port=VIEWER_PORT):
    """Start a rerun viewer (or find the one already on `port`); return the URL to stream to."""
    rr.spawn(port=port, connect=False)
    return f"rerun+http://127.0.0.1:{port}/proxy"


def recording_id(scene, box_every):
    """The same scene, parameters and recording resolution give the same recording id."""
    key = json.dumps({"scene": scene.name, **scene.parameters(), "box_every": box_every}, sort_keys=True)
    return hashlib.sha256(key.encode()).hexdigest()[:32]


def blueprint(scene, prefixes, histograms):
    """The default layout: for each part (one simulation) its box, its energies,
    its speed histograms and the scene's own plots, side by side."""
    columns = []
    for prefix in prefixes:
        columns.append(rrb.Vertical(
            rrb.Spatial2DView(origin=f"/{prefix}box", name=f"{prefix}box",
                              visual_bounds=rrb.VisualBounds2D(x_range=[0, 1], y_range=[0, 1])),
            rrb.TimeSeriesView(origin=f"/{prefix}energy", name=f"{prefix}kinetic energy"),
            rrb.Horizontal(*(rrb.BarChartView(origin=f"/{prefix}speed/{name}", name=f"{prefix}{name} speeds")
                             for name in histograms)),
            *(rrb.TimeSeriesView(origin=f"/{prefix}{root}", name=f"{prefix}{root}") for root in scene.plots),
            row_shares=[3, 2, 2] + [2] * len(scene.plots),
        ))
    return rrb.Blueprint(rrb.Horizontal(*columns), rrb.TimePanel(state="collapsed"))


class Recorder:
    """Logs a scene to `path` (and to a live viewer with `spawn`): the scalars at
    every frame, the discs and speed histograms at every `box_every`-th frame
    (default: the scene's own `box_every`)."""

    def __init__(self, path=None, spawn=False, box_every=None, flush_seconds=FLUSH_SECONDS):
        if box_every is not None and box_every < 1:
            raise ValueError(f"box_every must be a positive number of frames, got {box_every}")
        self.path = path
        self.spawn = spawn
        self.box_every = box_every
        self.flush_seconds = flush_seconds
        self.frames = 0

    def begin(self, scene, parts):
        """Open the recording for `scene`, whose parts are (entity prefix, Simulation)."""
        self.scene = scene
        self.every = self.box_every or scene.box_every
        first = parts[0][1]
        # Histograms only for species with enough discs to make one (not the projectile).
        self.histograms = [(label, name) for label, name in scene.species.items()
                           if (first.species == label).sum() >= MIN_HISTOGRAM]
        self.rec = rr.RecordingStream("gasviz", recording_id=recording_id(scene, self.every),
                                      send_properties=False)
        bp = blueprint(scene, [prefix for prefix, _ in parts], [name for _, name in self.histograms])
        # One set of sinks: save() and spawn() each replace the sinks before them.
        sinks = [rr.FileSink(str(self.path))] if self.path is not None else []
        if self.spawn:
            sinks.append(rr.GrpcSink(launch_viewer()))
        self.rec.set_sinks(*sinks, default_blueprint=bp)
        self.rec.log("/", rr.AnnotationContext([
            rr.AnnotationInfo(id=label, label=name, color=COLOURS[label % len(COLOURS)])
            for label, name in scene.species.items()]), static=True)
        self.bar_values = BarValues(BINS)
        self.pending = []
        self.unrecorded = {}  # prefix -> its last frame, if that got no snapshot
        self.flushed = time.perf_counter()
        self.events = scene.records_events
        self.labels = max(scene.species) + 1
        self.parts = {}
        for prefix, simulation in parts:
            self.add(prefix, simulation)

    def add(self, prefix, simulation):
        """Static entities of one part: walls, disc radii and species, histogram bins."""
        lx, ly = simulation.box
        self.rec.log(f"{prefix}box/walls", rr.LineStrips2D([[[0, 0], [lx, 0], [lx, ly], [0, ly], [0, 0]]],
                                                           colors=[(200, 200, 200)]), static=True)
        self.rec.log(f"{prefix}box/discs", rr.Points2D.from_fields(radii=simulation.radii,
                                                                   class_ids=simulation.species), static=True)
        edges = np.linspace(0.0, self.scene.top_speed(simulation), BINS + 1)  # fixed for the run
        # The bin centres once, statically; each frame then logs only the counts.
        # (BarChart.from_fields(abscissa=...) fails to convert in rerun 0.41, so
        # the abscissa batch is taken from a whole BarChart.)
        abscissa = [batch for batch in
                    rr.BarChart(np.zeros(BINS), abscissa=0.5 * (edges[1:] + edges[:-1])).as_component_batches()
                    if "abscissa" in str(batch.component_descriptor())]
        for _, name in self.histograms:
            self.rec.log(f"{prefix}speed/{name}", abscissa, static=True)
        self.parts[prefix] = (simulation.species, edges)

    def frame(self, frame, simulation, observed, prefix=""):
        labels, _ = self.parts[prefix]
        if frame.index % self.every == 0:
            self.snapshot(frame, prefix)
            self.unrecorded.pop(prefix, None)
        else:
            self.unrecorded[prefix] = frame
        energy = np.bincount(labels, weights=frame.kinetic_energies, minlength=self.labels)
        scalars = {"energy/total": energy.sum(), "collisions_per_disc": simulation.collisions_per_disc, **observed}
        for label, name in self.scene.species.items():
            scalars[f"energy/{name}"] = energy[label]
        self.pending.append((prefix, frame.index, frame.time, scalars))
        self.frames += 1
        if time.perf_counter() - self.flushed >= self.flush_seconds:
            self.flush()

    def end_part(self, prefix=""):
        """A part's run is over: its last frame gets a snapshot even off the box_every grid."""
        frame = self.unrecorded.pop(prefix, None)
        if frame is not None:
            self.snapshot(frame, prefix)

    def snapshot(self, frame, prefix):
        """The discs, the collisions since the previous frame (not since the previous
        snapshot), and the speed histograms."""
        rec = self.rec
        labels, edges = self.parts[prefix]
        rec.set_time("frame", sequence=frame.index)
        rec.set_time("sim_time", duration=frame.time)
        rec.log(f"{prefix}box/discs", rr.Points2D.from_fields(positions=frame.positions))
        if self.events:
            pair = frame.events.kind == sim.Events.PAIR
            rec.log(f"{prefix}box/collisions", rr.Points2D(frame.events.point[pair], radii=0.002,
                                                           colors=[(255, 255, 255)]))
        for label, name in self.histograms:
            # The last bin also holds every speed above the range, so each histogram counts every disc.
            # Equal bins from 0: the bin index is a division (np.histogram's search costs 5x more).
            index = (frame.speeds[labels == label] * (BINS / edges[-1])).astype(np.int64)
            counts = np.bincount(np.minimum(index, BINS - 1), minlength=BINS)
            rec.log(f"{prefix}speed/{name}", self.bar_values(counts))

    def flush(self):
        """Send the scalars of the frames since the last flush, one column per
        entity (one call instead of one per frame and entity: a rerun log call
        costs about 45 us), then flush the stream."""
        series = {}
        for prefix, index, t, scalars in self.pending:
            for key, value in scalars.items():
                series.setdefault(prefix + key, []).append((index, t, value))
        for entity, rows in series.items():
            index, t, value = (np.array(c) for c in zip(*rows))
            self.rec.send_columns(entity, indexes=[rr.TimeColumn("frame", sequence=index),
                                                   rr.TimeColumn("sim_time", duration=t)],
                                  columns=rr.Scalars.columns(scalars=value))
        self.pending = []
        self.rec.flush()
        self.flushed = time.perf_counter()

    def end(self):
        self.flush()
        self.rec.disconnect()
