"""Tables as files: every run as CSV rows, and tables of means as CSV and Markdown
(the Markdown compact enough to read: a mean and its spread in one column)."""

import csv
import json
from pathlib import Path


def write_rows(path, rows, columns=None):
    """`rows` (dicts) as CSV at `path`, in the order of `columns` (default: the first row's keys)."""
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(columns or rows[0]))
        writer.writeheader()
        writer.writerows(rows)


def write_table(stem, columns, rows, caption=None, parameters=None):
    """stem.csv and stem.md with the same rows (lists of values), and with a
    `caption` stem.json (the caption and `parameters`); returns the caption."""
    stem = Path(stem)
    if caption is not None:
        stem.with_suffix(".json").write_text(
            json.dumps({"caption": caption, "parameters": parameters}, indent=2, default=str)
        )
    with open(stem.with_suffix(".csv"), "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(columns)
        writer.writerows(rows)
    lines = ["| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]
    lines += ["| " + " | ".join(cell(v) for v in row) + " |" for row in rows]
    stem.with_suffix(".md").write_text("\n".join(lines) + "\n")
    return caption


def cell(value):
    return f"{value:.6g}" if isinstance(value, float) else str(value)


def write_means(stem, table, caption=None, parameters=None):
    """A table of means (dicts, as statistics.summarize makes them) as stem.csv,
    every column, and stem.md, where a value and its spread share a column,
    `mean ± std` (or `± sem` where only that is given), to 4 digits: the CSV
    holds the rest. Returns the caption (see write_table)."""
    columns = list(table[0])
    write_table(stem, columns, [[entry[c] for c in columns] for entry in table], caption, parameters)
    shown = [c for c in columns if not (c.endswith(("_std", "_sem")) and c.rsplit("_", 1)[0] in columns)]

    def value(entry, column):
        spread = next((entry[f"{column}_{k}"] for k in ("std", "sem") if f"{column}_{k}" in entry), None)
        if spread is None or not isinstance(spread, float) or spread != spread:  # none, or NaN (one run)
            return short(entry[column])
        return f"{short(entry[column])} ± {short(spread)}"

    lines = ["| " + " | ".join(c.replace("_", " ") for c in shown) + " |", "|" + "---|" * len(shown)]
    lines += ["| " + " | ".join(value(entry, c) for c in shown) + " |" for entry in table]
    Path(stem).with_suffix(".md").write_text("\n".join(lines) + "\n")
    return caption


def short(value):
    return f"{value:.4g}" if isinstance(value, float) else str(value)
