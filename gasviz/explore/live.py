"""The notebook's controls of a run going on (gasviz.explore.Explorer): the
settings a change can set (restitution, the walls', t_c), a heat or cool of the
whole gas or one group, the factor a click on a disc kicks it by, and pause,
resume and stop. They act through the Explorer's public methods (`change`,
`pause`, `resume`, `stop`), from the run's next frame; between runs they are
greyed out, and the scene's parameters, which set a run up, are greyed out
during one."""

import html

import ipywidgets as widgets

from ..scenes.changes import settings

EVERY_DISC = "every disc"
FACTORS = (-1.0, 1.0)  # a heat's and a kick's factor span these decades either side of 1
RUNNING_NOTE = (
    "<i>A run is going on: the controls above set up a run and act from the next; "
    "those below act on this one from its next frame.</i>"
)
IDLE_NOTE = "<i>The controls below act on a run while it goes on.</i>"


def factor_slider(description, value, tooltip):
    return widgets.FloatLogSlider(
        value=value,
        base=10,
        min=FACTORS[0],
        max=FACTORS[1],
        step=0.01,
        readout_format=".3g",
        description=description,
        tooltip=tooltip,
        continuous_update=False,
        style={"description_width": "120px"},
        layout=widgets.Layout(width="360px"),
    )


class LiveControls:
    """The widgets, wired to `explorer`; `box` shows them. `running(run, scene)` and `idle()` switch
    between a run and none; `failed` shows what a refused change said."""

    def __init__(self, explorer):
        self.explorer = explorer
        self.note = widgets.HTML(IDLE_NOTE)
        common = dict(
            continuous_update=False,
            style={"description_width": "120px"},
            layout=widgets.Layout(width="360px"),
            readout_format=".3g",
        )
        self.settings = {
            "restitution": widgets.FloatSlider(
                min=0.0,
                max=1.0,
                step=0.01,
                description="restitution",
                tooltip="the pair collisions' restitution from the next frame",
                **common,
            ),
            "wall_restitution": widgets.FloatSlider(
                min=0.0,
                max=1.0,
                step=0.01,
                description="wall restitution",
                tooltip="the walls' restitution from the next frame",
                **common,
            ),
            "tc": widgets.BoundedFloatText(
                min=0.0,
                max=1e300,
                description="t_c (time)",
                tooltip="the TC model's contact duration from the next frame (0: off)",
                style=common["style"],
                layout=common["layout"],
            ),
        }
        for name, widget in self.settings.items():
            widget.observe(lambda change, name=name: self._set(name, change["new"]), names="value")
        self.heat_factor = factor_slider(
            "heat factor", 2.0, "what the kinetic energies are multiplied by (below 1: a cooling)"
        )
        self.heat_group = widgets.Dropdown(
            options=[EVERY_DISC],
            description="of",
            style={"description_width": "30px"},
            layout=widgets.Layout(width="200px"),
        )
        self.heat = widgets.Button(description="Heat", icon="fire", tooltip="multiply the kinetic energies now")
        self.heat.on_click(lambda _: self._act(self.explorer.change, "heat", self._heat_value()))
        self.kick_factor = factor_slider(
            "kick factor",
            3.0,
            "a click on a disc in the viewer multiplies its velocity by this, and draws its path from then on",
        )
        self.click_note = widgets.HTML()
        self.pause = widgets.ToggleButton(
            description="Pause", icon="pause", tooltip="hold the run at its next frame; press again to go on"
        )
        self.pause.observe(self._pause, names="value")
        self.stop = widgets.Button(
            description="Stop",
            icon="stop",
            button_style="danger",
            tooltip="end the run at its next frame; its recording and summary are kept",
        )
        self.stop.on_click(lambda _: self._act(self.explorer.stop))
        self.status = widgets.HTML()
        self._syncing = False  # set while the widgets are made to show a run's values: no change then
        self.box = widgets.VBox(
            [
                self.note,
                widgets.HBox([self.settings["restitution"], self.settings["wall_restitution"], self.settings["tc"]]),
                widgets.HBox([self.heat_factor, self.heat_group, self.heat]),
                widgets.HBox([self.kick_factor, self.click_note]),
                widgets.HBox([self.pause, self.stop, self.status]),
            ]
        )
        self.idle()

    @property
    def widgets(self):
        return [
            *self.settings.values(),
            self.heat_factor,
            self.heat_group,
            self.heat,
            self.kick_factor,
            self.pause,
            self.stop,
        ]

    def running(self, simulation, scene, species):
        """A run has begun: show its settings now, its groups, what a click does; enable the controls."""
        self._syncing = True
        try:
            for name, value in settings(simulation).items():
                self.settings[name].value = value
            self.heat_group.options = [EVERY_DISC, *species.values()]
            self.heat_group.value = EVERY_DISC
            self.pause.value = False
            self.pause.description = "Pause"
        finally:
            self._syncing = False
        self.click_note.value = (
            "<i>a click in the box drops a projectile from above the point</i>"
            if scene.added_at(0.0, 0.0) is not None
            else "<i>a click on a disc kicks it by this factor</i>"
        )
        self.note.value = RUNNING_NOTE
        self.status.value = ""
        for widget in self.widgets:
            widget.disabled = False

    def idle(self):
        self.note.value = IDLE_NOTE
        self._syncing = True
        try:
            self.pause.value = False
            self.pause.description = "Pause"
        finally:
            self._syncing = False
        for widget in self.widgets:
            widget.disabled = True

    def _heat_value(self):
        group = self.heat_group.value
        return {"factor": self.heat_factor.value, **({} if group == EVERY_DISC else {"group": group})}

    def _pause(self, change):
        if self._syncing:
            return
        try:
            (self.explorer.pause if change["new"] else self.explorer.resume)()
            self.pause.description = "Resume" if change["new"] else "Pause"
            self.status.value = ""
        except RuntimeError as error:  # the run ended meanwhile: the button springs back
            self._syncing = True
            try:
                self.pause.value = False
            finally:
                self._syncing = False
            self.failed(error)

    def _set(self, name, value):
        self._act(self.explorer.change, name, value)

    def _act(self, method, *arguments):
        """Call `method`; what it refuses shows beside the buttons (the run goes on)."""
        if self._syncing:
            return
        try:
            method(*arguments)
            self.status.value = ""
        except (ValueError, RuntimeError) as error:
            self.failed(error)

    def failed(self, error):
        self.status.value = f"<span style='color:#c00'>{html.escape(str(error))}</span>"
