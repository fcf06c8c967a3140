"""Writing results: figures as PNG, PDF and a side-car JSON (caption and
parameters), tables as CSV and Markdown. Files only: matplotlib needs no display."""

import csv
import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (after choosing the backend)

__all__ = ["plt", "save_figure", "write_table"]


def save_figure(fig, stem, caption, parameters, dpi=110):
    """stem.png, stem.pdf and stem.json (caption and parameters)."""
    stem = Path(stem)
    fig.savefig(stem.with_suffix(".png"), dpi=dpi)
    fig.savefig(stem.with_suffix(".pdf"))
    plt.close(fig)
    stem.with_suffix(".json").write_text(json.dumps({"caption": caption, "parameters": parameters}, indent=2,
                                                    default=str))
    return caption


def write_table(stem, columns, rows):
    """stem.csv and stem.md with the same rows (lists of values)."""
    stem = Path(stem)
    with open(stem.with_suffix(".csv"), "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(columns)
        writer.writerows(rows)
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(_cell(v) for v in row) + " |" for row in rows]
    stem.with_suffix(".md").write_text("\n".join(lines) + "\n")


def _cell(value):
    return f"{value:.6g}" if isinstance(value, float) else str(value)
