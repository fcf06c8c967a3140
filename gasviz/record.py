"""Streaming a scene to a rerun recording (.rrd), one frame at a time.

Entity paths:
- box/walls          the box outline (static)
- box/discs          disc positions per frame; radii and species (class ids) static
- box/collisions     contact points of the pair collisions since the previous frame
- energy/total, energy/<species>   kinetic energy (Scalars)
- speed/<species>    speed histogram (BarChart), running; fixed bins, the last one open-ended
- quality/..., crater/..., collisions_per_disc   the scene's own numbers
Timelines: `sim_time` (simulated time, as a duration in seconds) and `frame`.
"""

import hashlib
import json

import numpy as np
import rerun as rr
import rerun.blueprint as rrb

import sim

# Species colours: light blue bed or gas, orange second species / projectile.
COLOURS = [(80, 150, 230), (240, 140, 40), (90, 200, 120), (200, 80, 160)]
FLUSH_EVERY = 10  # frames; a killed run keeps all but the last few
BINS = 40
MIN_HISTOGRAM = 10  # discs of a species below which it gets no speed histogram


def recording_id(scene):
    """The same scene and parameters give the same recording id."""
    key = json.dumps({"scene": scene.name, **scene.parameters()}, sort_keys=True)
    return hashlib.sha256(key.encode()).hexdigest()[:32]


def blueprint(scene, histograms):
    species = [f"/speed/{name}" for name in histograms]
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial2DView(origin="/box", name="box",
                              visual_bounds=rrb.VisualBounds2D(x_range=[0, 1], y_range=[0, 1])),
            rrb.Vertical(
                rrb.TimeSeriesView(origin="/energy", name="kinetic energy"),
                rrb.Horizontal(*(rrb.BarChartView(origin=path, name=path.split("/")[-1] + " speeds")
                                 for path in species)),
                *(rrb.TimeSeriesView(origin=f"/{root}", name=root) for root in scene.plots),
            ),
            column_shares=[3, 2],
        ),
        rrb.TimePanel(state="collapsed"),
    )


class Recorder:
    """Logs a scene to `path` (and to a live viewer with `spawn`)."""

    def __init__(self, path=None, spawn=False):
        self.path = path
        self.spawn = spawn
        self.frames = 0

    def begin(self, scene, simulation):
        self.scene = scene
        self.labels = simulation.species
        self.masses = simulation.masses
        # Histograms only for species with enough discs to make one (not the projectile).
        self.histograms = [(label, name) for label, name in scene.species.items()
                           if (self.labels == label).sum() >= MIN_HISTOGRAM]
        self.rec = rr.RecordingStream("gasviz", recording_id=recording_id(scene), send_properties=False)
        bp = blueprint(scene, [name for _, name in self.histograms])
        if self.path is not None:
            self.rec.save(str(self.path), default_blueprint=bp)
        if self.spawn:
            self.rec.spawn(default_blueprint=bp)
        lx, ly = simulation.box
        self.rec.log("box/walls", rr.LineStrips2D([[[0, 0], [lx, 0], [lx, ly], [0, ly], [0, 0]]],
                                                  colors=[(200, 200, 200)]), static=True)
        self.rec.log("/", rr.AnnotationContext([
            rr.AnnotationInfo(id=label, label=name, color=COLOURS[label % len(COLOURS)])
            for label, name in scene.species.items()]), static=True)
        self.rec.log("box/discs", rr.Points2D.from_fields(radii=simulation.radii, class_ids=self.labels),
                     static=True)
        self.edges = np.linspace(0.0, scene.top_speed(simulation), BINS + 1)  # fixed for the run
        centres = 0.5 * (self.edges[1:] + self.edges[:-1])
        # The bin centres once, statically; each frame then logs only the counts.
        # (BarChart.from_fields(abscissa=...) fails to convert in rerun 0.41, so
        # the abscissa batch is taken from a whole BarChart.)
        abscissa = [batch for batch in rr.BarChart(np.zeros(BINS), abscissa=centres).as_component_batches()
                    if "abscissa" in str(batch.component_descriptor())]
        for _, name in self.histograms:
            self.rec.log(f"speed/{name}", abscissa, static=True)

    def frame(self, frame, simulation, observed):
        rec = self.rec
        rec.set_time("frame", sequence=frame.index)
        rec.set_time("sim_time", duration=frame.time)
        rec.log("box/discs", rr.Points2D.from_fields(positions=frame.positions))
        pair = frame.events.kind == sim.Events.PAIR
        rec.log("box/collisions", rr.Points2D(frame.events.point[pair], radii=0.002, colors=[(255, 255, 255)]))
        energy = sim.kinetic_energies(frame.velocities, self.masses)
        rec.log("energy/total", rr.Scalars(energy.sum()))
        speeds = sim.speeds(frame.velocities)
        for label, name in self.scene.species.items():
            rec.log(f"energy/{name}", rr.Scalars(energy[self.labels == label].sum()))
        for label, name in self.histograms:
            # The last bin also holds every speed above the range, so each histogram counts every disc.
            counts, _ = np.histogram(np.minimum(speeds[self.labels == label], self.edges[-1]), bins=self.edges)
            rec.log(f"speed/{name}", rr.BarChart.from_fields(values=counts))
        rec.log("collisions_per_disc", rr.Scalars(simulation.collisions_per_disc))
        for key, value in observed.items():
            rec.log(key, rr.Scalars(value))
        self.frames += 1
        if self.frames % FLUSH_EVERY == 0:
            rec.flush()

    def end(self):
        self.rec.flush()
        self.rec.disconnect()
