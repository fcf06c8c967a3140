"""Figures as files: PNG, PDF and a side-car JSON (caption and parameters).
matplotlib draws without a display (its Agg backend)."""

import json
import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after choosing the backend)

__all__ = ["log_log", "plt", "save_figure", "scanned_axis"]

# A scan whose values span this factor or more is read on a logarithmic axis (gravity 3 to 100, say).
LOG_SPAN = 10.0
LABEL_WIDTH = 42  # characters of an axis label's line under a panel of a row of three


def save_figure(fig, stem, caption, parameters, dpi=110):
    """stem.png, stem.pdf and stem.json (caption and parameters); returns the caption."""
    stem = Path(stem)
    fig.savefig(stem.with_suffix(".png"), dpi=dpi)
    fig.savefig(stem.with_suffix(".pdf"))
    plt.close(fig)
    stem.with_suffix(".json").write_text(
        json.dumps({"caption": caption, "parameters": parameters}, indent=2, default=str)
    )
    return caption


def scanned_axis(ax, values, label):
    """The x axis of a scan over `values`: logarithmic where they are positive and span LOG_SPAN or more
    (a power law reads as a line there), else linear; labelled."""
    values = [float(v) for v in values]
    if values and min(values) > 0 and max(values) >= LOG_SPAN * min(values):
        ax.set_xscale("log")
    # A parameter's words and unit: long beside three panels, wrapped to stay under its own (the last
    # panel's would otherwise run off the figure).
    ax.set_xlabel("\n".join(textwrap.wrap(label, LABEL_WIDTH)), fontsize=9)


def log_log(ax, xlabel, ylabel):
    """Both axes logarithmic, labelled, with the legend."""
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.legend(fontsize=8)
