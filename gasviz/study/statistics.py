"""Statistics over independent runs (seeds): means and spreads, groups of
runs, and straight-line fits. A single run has no spread: its standard
deviation and standard error are NaN, never 0."""

import math

import numpy as np


def spread(values, axis=0):
    """Mean, standard deviation (ddof 1) and standard error of the mean of
    `values` over `axis` (the runs)."""
    x = np.asarray(values, float)
    runs = x.shape[axis]
    mean = x.mean(axis=axis)
    std = x.std(axis=axis, ddof=1) if runs > 1 else np.full_like(mean, math.nan)
    return mean, std, std / math.sqrt(runs)


def summarize(rows, keys, values):
    """Rows (dicts) grouped by the values of `keys`, in order of first appearance:
    for each group its number of runs and, for each of `values`, the mean
    `v`, the standard deviation `v_std` and the standard error `v_sem`."""
    groups = {}
    for row in rows:
        groups.setdefault(tuple(row[k] for k in keys), []).append(row)
    table = []
    for key, group in groups.items():
        entry = dict(zip(keys, key), runs=len(group))
        for v in values:
            mean, std, sem = spread([g[v] for g in group])
            entry.update({v: float(mean), f"{v}_std": float(std), f"{v}_sem": float(sem)})
        table.append(entry)
    return table


def spread_of(entry, v, missing=None):
    """{mean, std, sem} of `v` from a `summarize` entry, `missing` for each where the entry has none."""
    return {k: entry.get(f"{v}{suffix}", missing) for k, suffix in (("mean", ""), ("std", "_std"), ("sem", "_sem"))}


def fit_line(x, y):
    """How y follows x: a least-squares line (slope and its error, intercept,
    R^2), the change of y over the range relative to its mean, and where x and
    y are positive the exponent of a power law (log-log slope). 'Roughly
    linear' shows as R^2 near 1 and an exponent near 1; 'independent' as a
    slope within its error of 0. R^2 is None when y does not vary at all;
    None in all for fewer than 3 points or a single x."""
    x, y = np.asarray(x, float), np.asarray(y, float)
    if len(x) < 3 or np.ptp(x) == 0:
        return None
    (slope, intercept), cov = np.polyfit(x, y, 1, cov="unscaled")
    residual = y - (slope * x + intercept)
    scale = residual @ residual / (len(x) - 2)
    total = ((y - y.mean()) ** 2).sum()
    fit = {
        "slope": float(slope),
        "slope_error": float(np.sqrt(cov[0, 0] * scale)),
        "intercept": float(intercept),
        "r2": float(1.0 - (residual @ residual) / total) if total > 0 else None,
        "relative_change": float(np.ptp(y) / abs(y.mean())) if y.mean() != 0 else None,
    }
    if (x > 0).all() and (y > 0).all():
        fit["power_law_exponent"] = float(np.polyfit(np.log(x), np.log(y), 1)[0])
    return fit
