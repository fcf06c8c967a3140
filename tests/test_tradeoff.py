"""`gasviz tradeoff --quick`."""

import csv
import json

import pytest
from typer.testing import CliRunner

from gasviz.analysis import KS_NOISE
from gasviz.cli.commands import app

from .helpers import command_output

runner = CliRunner()


def table(out, knob):
    with open(out / f"{knob}.csv", newline="") as f:
        return [
            {k: float(v) if k not in ("setting", "value") else v for k, v in row.items()} for row in csv.DictReader(f)
        ]


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    return command_output(tmp_path_factory, "tradeoff", "--quick")


@pytest.mark.slow  # gasviz tradeoff --quick, once per suite: 10-20 s
def test_every_knob_writes_runs_table_plot_and_caption(quick):
    captions = (quick / "README.md").read_text()
    for knob in ("gas-size", "stop", "tc", "cooling-tc", "crater-n", "recording"):
        for suffix in ("-runs.csv", ".csv", ".md", ".png", ".pdf", ".json"):
            assert (quick / f"{knob}{suffix}").stat().st_size > 100, (knob, suffix)
        assert json.loads((quick / f"{knob}.json").read_text())["caption"] in captions


@pytest.mark.slow  # gasviz tradeoff --quick, once per suite: 10-20 s
def test_the_tables_are_readable_a_mean_and_its_spread_in_one_column(quick):
    for knob in ("gas-size", "stop", "tc", "cooling-tc", "crater-n", "recording"):
        header, rule, first = (quick / f"{knob}.md").read_text().splitlines()[:3]
        columns = header.strip("|").split("|")
        assert len(columns) <= 12 and not any("sem" in c or "std" in c for c in columns), (knob, columns)
        assert " ± " in first, knob
        assert f"`{knob}.png`" in (quick / "README.md").read_text()


@pytest.mark.slow  # gasviz tradeoff --quick, once per suite: 10-20 s
def test_the_gas_reaches_maxwell_within_ten_collisions_per_disc(quick):
    rows = {row["collisions_per_disc"]: row for row in table(quick, "stop")}
    floor = KS_NOISE / 4000**0.5
    assert rows[0.5]["ks"] > 20 * floor  # still near the initial delta
    assert rows[0.5]["ks"] > rows[2]["ks"] > rows[5]["ks"] > rows[10]["ks"]
    assert rows[10]["ks"] < 2 * floor and rows[20]["ks"] < 2 * floor  # sampling noise only


@pytest.mark.slow  # gasviz tradeoff --quick, once per suite: 10-20 s
def test_more_discs_and_snapshots_bring_the_speeds_closer_to_maxwell(quick):
    rows = {(row["n"], row["snapshots"]): row for row in table(quick, "gas-size")}
    assert rows[4000, 5]["pooled_ks"] < rows[1000, 1]["pooled_ks"]
    assert rows[4000, 5]["pooled_kde_l2"] < rows[1000, 1]["pooled_kde_l2"]
    for row in rows.values():  # at equilibrium: within the noise of the samples
        assert row["pooled_ks"] < 3 * row["ks_noise_floor"]


@pytest.mark.slow  # gasviz tradeoff --quick, once per suite: 10-20 s
def test_tc_small_enough_leaves_the_crater_alone(quick):
    rows = {row["tc"]: row for row in table(quick, "tc")}
    assert all(row["finished"] == 1.0 for row in rows.values())
    assert abs(rows[1e-6]["size_change"]) < 0.05 and abs(rows[1e-5]["size_change"]) < 0.05
    # Energy left at the stop time: the model's elastic collisions keep a little more of it.
    assert abs(rows[1e-6]["energy_fraction_change"]) < 0.02 and abs(rows[1e-5]["energy_fraction_change"]) < 0.03
    assert rows[1e-5]["elastic_share"] > rows[1e-6]["elastic_share"] > rows[1e-7]["elastic_share"] > 0


@pytest.mark.slow  # gasviz tradeoff --quick, once per suite: 10-20 s
def test_recording_costs_grow_with_frames_and_the_curve_error_falls(quick):
    rows = {(row["fps"], row["box_every"]): row for row in table(quick, "recording")}
    assert rows[200, 1]["megabytes"] > rows[50, 1]["megabytes"] > rows[50, 4]["megabytes"]
    assert rows[200, 1]["frames"] > 3 * rows[50, 1]["frames"]
    assert rows[200, 1]["energy_curve_error"] < rows[50, 1]["energy_curve_error"]


def test_unknown_knob_is_refused_before_anything_is_written(tmp_path):
    result = runner.invoke(app, ["tradeoff", "--knob", "colour", "--out", str(tmp_path / "t")])
    assert result.exit_code == 2 and "colour" in result.output and not (tmp_path / "t").exists()


def test_summarize_groups_in_order_with_sample_statistics():
    from gasviz.study.statistics import summarize

    rows = [dict(k="a", x=1.0), dict(k="b", x=5.0), dict(k="a", x=3.0)]
    a, b = summarize(rows, ("k",), ("x",))
    assert (a["k"], a["runs"], a["x"], a["x_std"]) == ("a", 2, 2.0, pytest.approx(2**0.5))  # ddof 1
    assert a["x_sem"] == pytest.approx(1.0)
    assert b["runs"] == 1 and b["x"] == 5.0 and b["x_std"] != b["x_std"]  # one run: nan, not 0


@pytest.mark.slow  # gasviz tradeoff --quick, once per suite: 10-20 s
def test_the_default_tc_carries_a_cooling_gas_through_collapse_and_leaves_its_cooling_alone(quick):
    rows = {(row["xi"], row["tc_fraction"]): row for row in table(quick, "cooling-tc")}
    assert rows[0.3, 0.0]["collapsed"] == 3 and rows[0.3, 1e-6]["collapsed"] == rows[0.3, 1e-4]["collapsed"] == 0
    assert rows[0.8, 0.0]["collapsed"] == 0  # mildly inelastic: no collapse, t_c = 0 is the reference
    for xi in (0.8, 0.3):  # the energy at a fixed time does not move beyond its error
        assert abs(rows[xi, 1e-4]["change_in_errors"]) < 2 and abs(rows[xi, 1e-4]["change"]) < 0.02
