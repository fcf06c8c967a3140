"""The crater's parameter scan as a notebook widget."""

import threading

import ipywidgets as widgets

from .controls import as_text, in_background
from .pictures import png_of
from ..scenes.checks import ParameterError
from ..scenes.parameters import numbers_in


class CraterScan:
    """The crater's parameter scan as a widget: the quantity scanned, its
    values and the number of seeds; the plot of the crater's measures against
    the value grows as each run finishes (runs go one by one, in this process)."""

    def __init__(self, vary="mass-ratio", values=(1, 2, 4), seeds=2, **crater):
        from ..scenes.crater import SCANNED
        from ..study.scan import scanned

        self.crater = crater
        self.vary = widgets.Dropdown(options=list(SCANNED), value=scanned(vary), description="vary")
        self.values_text = widgets.Text(value=as_text(values), description="values")
        self.seeds = widgets.BoundedIntText(value=seeds, min=1, max=100, description="seeds")
        self.button = widgets.Button(description="Scan", button_style="primary", icon="play")
        self.button.on_click(
            lambda _: in_background(self.button, self.status, lambda: f"{len(self.scan())} runs", "gasviz-scan")
        )
        self.progress = widgets.IntProgress(value=0, min=0, max=1, description="runs")
        self.status = widgets.HTML()
        self.plot = widgets.Image(format="png")
        self.rows = []
        self._busy = threading.Lock()

    def scan(self):
        """Run every (value, seed), updating the plot after each; returns the rows (as `gasviz scan crater`'s)."""
        from ..study import runs
        from ..study.scan import check_scan, scan_row

        if not self._busy.acquire(blocking=False):
            raise RuntimeError("a scan is going on: wait for it to end")
        try:
            try:
                values = numbers_in(self.values_text.value)
            except ValueError as error:
                raise ParameterError(f"{{values}} {error}", "values") from None
            vary, seeds = self.vary.value, self.seeds.value
            name, values, crater = check_scan(vary, values, seeds, self.crater)
            tasks = [(value, seed) for value in values for seed in range(seeds)]
            self.rows, self.progress.max, self.progress.value = [], len(tasks), 0
            for value, seed in tasks:
                self.rows.append(scan_row(name, value, runs.crater(**{**crater, name: value, "seed": seed})))
                self.progress.value += 1
                self.plot.value = scan_plot(self.rows, vary)
            return self.rows
        finally:
            self._busy.release()

    def _ipython_display_(self):
        from IPython.display import display

        display(
            widgets.VBox(
                [
                    widgets.HBox([self.vary, self.values_text, self.seeds]),
                    widgets.HBox([self.button, self.progress, self.status]),
                    self.plot,
                ]
            )
        )


def scan_plot(rows, vary):
    """The scan's plot so far (as `gasviz scan crater` draws it), as PNG bytes."""
    from ..study.plots import plt
    from ..study.scan import MEASURES, draw_scan, scan_result

    fig, axes = plt.subplots(1, len(MEASURES), figsize=(9, 2.8), constrained_layout=True)
    draw_scan(axes, scan_result(rows, {}, vary))
    return png_of(fig)
