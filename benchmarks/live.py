"""How soon a change made in the notebook shows: from the call a control makes
(`Explorer.change`, or `Explorer.click` for a click in the box) to the moment
the recorder hands the viewer the first frame after the change was made (the
frame that shows it), measured in the kernel, as the notebook's time from Run
to the first frame is. The viewer is the notebook's, with no browser (what it
is sent is queued), so the figures leave out the browser's drawing.

For each of `--runs` runs of the scene, `--changes` changes are asked for at
random moments (from a seeded generator) while it runs, alternating a setting
(restitution) and a click (the crater: a projectile dropped above a random x);
the script prints the median, 90th percentile and largest delay of each kind,
with the frame interval of the run beside them.

    python benchmarks/live.py                    # the study's crater, 5 runs of 6 changes (about 30 s)
    python benchmarks/live.py --scene equilibrium --runs 2
"""

import argparse
import statistics
import threading
import time

import numpy as np

from gasviz.explore import explorer
from gasviz.recording.record import Recorder


class TimedRecorder(Recorder):
    """A Recorder that notes when each flush hands the viewer its frames: (time, last frame index)."""

    flushes = []

    def handle(self, item):
        if item[0] == "frame":
            self.latest = item[2].index
        super().handle(item)

    def flush(self):
        super().flush()
        TimedRecorder.flushes.append((time.perf_counter(), getattr(self, "latest", -1)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--scene", default="crater", help="a built-in scene (default: the study's crater)")
    parser.add_argument("--runs", type=int, default=5, help="runs of the scene")
    parser.add_argument("--changes", type=int, default=6, help="changes asked for in each run")
    parser.add_argument("--seed", type=int, default=0, help="seed of the changes' moments and places")
    options = parser.parse_args()
    explorer.Recorder = TimedRecorder  # the Explorer's recorder, timed
    app = explorer.Explorer(options.scene)
    rng = np.random.default_rng(options.seed)
    delays = {"setting": [], "click": []}
    intervals = []
    for _ in range(options.runs):
        TimedRecorder.flushes = []
        asked = []  # (kind, time asked, index of the change among the run's)
        before = app.current
        worker = threading.Thread(target=app.run)
        worker.start()
        while app._live is None or app.current is before or not app.current.parts:
            time.sleep(0.001)
        log = app.current
        for k in range(options.changes):
            time.sleep(rng.uniform(0.02, 0.12))
            if not worker.is_alive() or app._live is None:
                break
            try:
                if k % 2:
                    kind = "click"
                    app.click(rng.uniform(0.1, 0.9) * app.current.scene.box[0], 0.0, disc=int(rng.integers(10)))
                else:
                    kind = "setting"
                    app.change("restitution", float(rng.uniform(0.4, 0.9)))
            except RuntimeError:  # the run ended meanwhile
                break
            asked.append((kind, time.perf_counter()))
        worker.join()
        times = log.parts[next(iter(log.parts))].times
        intervals.append(statistics.median(np.diff(times)))
        made = [change["at"] for change in log.made]
        for (kind, t0), at in zip(asked, made):
            index = times.index(at)  # the frame the change was made after; the next one shows it
            shown = next((t for t, latest in TimedRecorder.flushes if latest > index and t >= t0), None)
            if shown is not None:
                delays[kind].append(shown - t0)
    summary = log.summary["runs"][0]
    print(
        f"{options.scene}: {summary['discs']} discs, {options.runs} runs, frames every "
        f"{statistics.median(intervals):.3g} of simulated time"
    )
    for kind, values in delays.items():
        if values:
            values = np.array(values)
            print(
                f"  {kind:8s} {len(values):3d} changes: delay to the frame that shows it: median "
                f"{np.median(values):.3f} s, 90 % {np.quantile(values, 0.9):.3f} s, largest {values.max():.3f} s"
            )


if __name__ == "__main__":
    main()
