"""The panel's pictures: matplotlib figures as PNG bytes for the notebook's image widgets."""

import io


def story_plot(story):
    """The picked disc's speed and kinetic energy against time, as PNG bytes."""
    from ..study.plots import plt

    fig, (left, right) = plt.subplots(1, 2, figsize=(7.2, 2.2), constrained_layout=True)
    left.plot(story["time"], story["speed"], ".-", ms=3)
    left.set_xlabel("simulated time")
    left.set_ylabel("speed (length / time)")
    right.plot(story["time"], story["kinetic_energy"], ".-", ms=3, color="C1")
    right.set_xlabel("simulated time")
    right.set_ylabel("kinetic energy (energy)")
    return png_of(fig)


def png_of(fig):
    """A matplotlib figure as PNG bytes (and closed)."""
    from ..study.plots import plt

    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=90)
    plt.close(fig)
    return buffer.getvalue()
