"""Tables as files: every run as CSV rows, and tables of means as CSV and Markdown."""

import csv
from pathlib import Path


def write_rows(path, rows, columns=None):
    """`rows` (dicts) as CSV at `path`, in the order of `columns` (default: the first row's keys)."""
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(columns or rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def write_table(stem, columns, rows):
    """stem.csv and stem.md with the same rows (lists of values)."""
    stem = Path(stem)
    with open(stem.with_suffix(".csv"), "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(columns)
        writer.writerows(rows)
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(cell(v) for v in row) + " |" for row in rows]
    stem.with_suffix(".md").write_text("\n".join(lines) + "\n")


def cell(value):
    return f"{value:.6g}" if isinstance(value, float) else str(value)
