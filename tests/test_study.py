"""The study's outputs: `gasviz figures --quick`, crater scans, and ensembles
on local processes and on a Dask cluster."""

import csv
import json

import numpy as np
import pytest
from typer.testing import CliRunner

from gasviz.cli.commands import app
from gasviz.study.ensemble import run_all
from gasviz.study.scan import COLUMNS, scan_crater

from .helpers import command_output

runner = CliRunner()


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def quick_figures(tmp_path_factory):
    return command_output(tmp_path_factory, "figures", "--quick")


@pytest.mark.slow  # gasviz figures --quick, once per suite: 10-20 s
def test_every_figure_comes_with_its_caption_parameters_and_seeds(quick_figures):
    for name in (
        "speeds-equilibrium",
        "kde-deviation",
        "speeds-mixture",
        "dissipation",
        "temperature-ratio",
        "crater-snapshots",
        "crater-mass-ratio",
    ):
        for suffix in (".png", ".pdf"):
            assert (quick_figures / f"{name}{suffix}").stat().st_size > 1000
        side = json.loads((quick_figures / f"{name}.json").read_text())
        assert f"- `{name}.png`: {side['caption']}" in (quick_figures / "README.md").read_text()  # named
        assert "{'" not in side["caption"] and "(5, " not in side["caption"]  # no Python reprs
        if name == "crater-mass-ratio":  # the scan's JSON: fixed parameters, and a seed in every row
            assert side["fixed"]["n"] == 1500 and {row["seed"] for row in side["rows"]} == {0, 1}
            # The bed is deep enough for the heaviest projectile, and the caption says so.
            assert side["fixed"]["bed_depth"] == 1.5 and not any(row["reached_floor"] for row in side["rows"])
            assert "no run reached the floor" in side["caption"]
            continue
        assert "seed" in side["parameters"] or "seeds" in side["parameters"], name


@pytest.mark.slow  # gasviz figures --quick, once per suite: 10-20 s
def test_table1_matches_kinetic_theory_within_its_errors(quick_figures):
    rows = read_csv(quick_figures / "table1-mixture.csv")
    assert [r["species"] for r in rows] == ["light", "heavy"]
    md = (quick_figures / "table1-mixture.md").read_text().splitlines()
    assert len(md) == 4 and md[0].startswith("| species")
    for row in rows:
        speed, speed_error, speed_theory, energy, energy_error, energy_theory = (
            float(row[k])
            for k in ("mean speed", "speed error", "speed theory", "mean kinetic energy", "energy error", "kT (theory)")
        )
        assert 0 < speed_error < 0.01 * speed and 0 < energy_error < 0.01 * energy
        assert abs(speed - speed_theory) < 4 * speed_error
        assert abs(energy - energy_theory) < 4 * energy_error
    # m0 = 10, v0 = 5: kT = E/N = (10 + 40) / 2 x 25 / 2 = 312.5; the study's numbers are within 1 % of it.
    assert float(rows[0]["kT (theory)"]) == pytest.approx(312.5)


@pytest.mark.slow  # gasviz figures --quick, once per suite: 10-20 s
def test_equilibrium_numbers_say_maxwell(quick_figures):
    numbers = {r["quantity"]: float(r["value"]) for r in read_csv(quick_figures / "equilibrium.csv")}
    assert numbers["KS p-value, last snapshot"] > 1e-3
    assert numbers["KS D, pooled"] < 0.02
    assert numbers["KDE L2 deviation"] < 0.05 * 0.79  # under 5 % of the law's own L2 norm (0.79 at kT = 5, m = 10)


@pytest.mark.slow  # gasviz figures --quick, once per suite: 10-20 s
def test_the_tables_are_listed_with_their_captions(quick_figures):
    index = (quick_figures / "README.md").read_text()
    for name in ("equilibrium", "table1-mixture", "dissipation-numbers"):
        caption = json.loads((quick_figures / f"{name}.json").read_text())["caption"]
        assert f"- `{name}.md`: {caption}" in index


@pytest.mark.slow  # gasviz figures --quick, once per suite: 10-20 s
def test_dissipation_breaks_equipartition_only_when_inelastic(quick_figures):
    rows = {float(r["xi"]): r for r in read_csv(quick_figures / "dissipation-numbers.csv")}
    ratio = {xi: float(r["T(heavy)/T(light)"]) for xi, r in rows.items()}
    assert ratio[1.0] == pytest.approx(1.0, abs=0.1)
    assert ratio[0.8] > ratio[0.9] > 1.1
    assert float(rows[1.0]["energy / initial"]) == pytest.approx(1.0, rel=1e-12)
    assert float(rows[0.8]["energy / initial"]) < float(rows[0.9]["energy / initial"]) < 0.5


def test_crater_scan_in_xi_stops_at_one_time_and_writes_its_files(tmp_path):
    result = runner.invoke(
        app,
        [
            "scan",
            "crater",
            "--vary",
            "xi",
            "--values",
            "0.3,0.9",
            "--seeds",
            "2",
            "--n",
            "300",
            "--out",
            str(tmp_path),
            "--workers",
            "1",
        ],
    )
    assert result.exit_code == 0, result.output
    rows = read_csv(tmp_path / "crater-xi.csv")
    assert list(rows[0]) == ["xi", *COLUMNS] and len(rows) == 4  # the scanned parameter names its column
    assert [(float(r["xi"]), int(r["seed"])) for r in rows] == [(0.3, 0), (0.3, 1), (0.9, 0), (0.9, 1)]
    assert {r["stop_reason"] for r in rows} == {"time"}
    assert {float(r["simulated_time"]) for r in rows} == {0.3}
    data = json.loads((tmp_path / "crater-xi.json").read_text())
    assert data["fixed"]["until_time"] == 0.3 and data["rows"][0]["size"] == int(rows[0]["size"])
    # The same seed is the same bed for both values; a livelier bed (xi = 0.9) moves more of it.
    sizes = {(float(r["xi"]), int(r["seed"])): int(r["size"]) for r in rows}
    assert all(sizes[0.9, s] > sizes[0.3, s] for s in (0, 1))
    assert (tmp_path / "crater-xi.png").exists() and (tmp_path / "crater-xi.pdf").exists()


def test_a_scan_varies_a_crater_option_by_its_name_and_takes_the_old_names_for_a_release(tmp_path):
    help_text = " ".join(runner.invoke(app, ["scan", "crater", "--help"], env={"COLUMNS": "300"}).output.split())
    assert "mass-ratio" in help_text and "bed-depth" in help_text  # the choices, from the crater's declaration
    result = runner.invoke(
        app,
        [
            "scan",
            "crater",
            "--vary",
            "mass",
            "--values",
            "10",
            "--seeds",
            "1",
            "--n",
            "200",
            "--out",
            str(tmp_path),
            "--workers",
            "1",
        ],
    )
    assert result.exit_code == 0 and "--vary mass is now --vary mass-ratio" in result.output, result.output
    assert (tmp_path / "crater-mass-ratio.csv").exists() and "--mass-ratio 10 bed disc masses" in result.output


def test_scan_rejects_bad_values_naming_them():
    result = runner.invoke(app, ["scan", "crater", "--vary", "colour", "--values", "1"])
    assert result.exit_code == 2 and "--vary" in result.output and "colour" in result.output
    result = runner.invoke(app, ["scan", "crater", "--vary", "mass", "--values", "1,x"])
    assert result.exit_code == 2 and "--values" in result.output
    with pytest.raises(ValueError, match="seeds"):
        scan_crater("mass", [1.0], 0)


def without_wall_time(rows):
    return [{k: v for k, v in row.items() if k != "wall_time"} for row in rows]


def test_local_processes_dask_and_one_process_give_the_same_results():
    distributed = pytest.importorskip("distributed")
    crater = dict(n=150, fps=100.0)
    serial, _ = scan_crater("mass", [10.0, 30.0], 2, workers=1, **crater)
    done = []
    parallel, _ = scan_crater("mass", [10.0, 30.0], 2, workers=2, progress=lambda d, t: done.append((d, t)), **crater)
    assert done == [(1, 4), (2, 4), (3, 4), (4, 4)]  # one tick per finished run
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster:
        on_dask, _ = scan_crater("mass", [10.0, 30.0], 2, scheduler=cluster.scheduler_address, **crater)
    assert without_wall_time(serial) == without_wall_time(parallel) == without_wall_time(on_dask)


def power(base, exponent):
    return base**exponent


def test_run_all_keeps_task_order_and_rejects_no_workers():
    tasks = [dict(base=b, exponent=3) for b in range(6)]
    assert run_all(power, tasks, workers=2) == [b**3 for b in range(6)]
    with pytest.raises(ValueError, match="workers"):
        run_all(power, tasks, workers=0)


def scan_on_an_unreachable_scheduler(tmp_path):
    """A one-run crater scan sent to a Dask scheduler no one listens at."""
    scan = ["scan", "crater", "--vary", "mass", "--values", "10", "--seeds", "1", "--n", "300"]
    return [*scan, "--scheduler", "tcp://127.0.0.1:1", "--out", str(tmp_path)]


def test_an_unreachable_scheduler_is_a_one_line_error(monkeypatch, tmp_path):
    pytest.importorskip("distributed")
    from gasviz.study import ensemble

    monkeypatch.setattr(ensemble, "CONNECT_SECONDS", 0.5)
    result = runner.invoke(app, scan_on_an_unreachable_scheduler(tmp_path))
    assert result.exit_code == 2 and "cannot reach the Dask scheduler at tcp://127.0.0.1:1" in result.output


def scan_rows(values, sizes, finished=None):
    return [
        dict(
            mass=v,
            seed=k,
            finished=True if finished is None else finished[i],
            size=s,
            depth=0.1 * s,
            area=0.01 * s,
            reached_floor=False,
        )
        for i, (v, k, s) in enumerate(zip(values, range(len(values)), sizes))
    ]


def test_scan_statistics_leave_out_stalled_runs_and_fits_find_a_line():
    from gasviz.study.scan import fits, statistics

    rows = scan_rows([1, 1, 2, 2, 3, 3, 3], [10, 12, 20, 22, 30, 32, 999], finished=[True] * 6 + [False])
    stats = statistics(rows, "mass")
    assert [(s["value"], s["runs"], s["stalled"]) for s in stats] == [(1, 2, 0), (2, 2, 0), (3, 2, 1)]
    assert stats[2]["size"]["mean"] == 31.0  # the stalled 999 is not in it
    fit = fits(stats)["size"]
    assert fit["slope"] == pytest.approx(10.0) and fit["r2"] == pytest.approx(1.0)
    assert fit["power_law_exponent"] == pytest.approx(np.polyfit(np.log([1, 2, 3]), np.log([11, 21, 31]), 1)[0])


@pytest.mark.parametrize("values, scale", [([3, 10, 30, 100], "log"), ([5, 10, 20], "linear")])
def test_a_scan_spanning_a_decade_is_drawn_on_a_log_axis(values, scale):
    """A power law over gravity 3 to 100 reads as a line on a log axis; the study's mass ratios 5 to 20 keep
    a linear one."""
    from gasviz.study.plots import plt
    from gasviz.study.scan import draw_scan, fits, statistics

    stats = statistics(scan_rows(values, [10 * v for v in values]), "mass")
    result = {"vary": "mass-ratio", "parameter": "mass", "rows": scan_rows(values, [10 * v for v in values])}
    fig, axes = plt.subplots(1, 3)
    draw_scan(axes, {**result, "statistics": stats, "fits": fits(stats)})
    assert [ax.get_xscale() for ax in axes] == [scale] * 3
    plt.close(fig)


def test_a_measure_that_does_not_vary_has_no_r2():
    from gasviz.study.scan import fits, statistics

    fit = fits(statistics(scan_rows([1, 2, 3], [50, 50, 50]), "mass"))["size"]
    assert fit["r2"] is None and fit["slope"] == pytest.approx(0.0, abs=1e-12) and fit["relative_change"] == 0.0


def test_a_bad_scan_value_fails_before_any_run_and_names_it(tmp_path):
    result = runner.invoke(app, ["scan", "crater", "--vary", "speed", "--values", "2,-5", "--out", str(tmp_path)])
    assert result.exit_code == 2 and "--values -5: --speed must be" in result.output
    result = runner.invoke(app, ["scan", "crater", "--vary", "mass", "--values", "5,5", "--out", str(tmp_path)])
    assert result.exit_code == 2 and "repeat" in result.output
    result = runner.invoke(app, ["scan", "crater", "--vary", "mass", "--mass-ratio", "3", "--values", "5"])
    assert result.exit_code == 2 and "--mass-ratio" in result.output
    assert not list(tmp_path.iterdir())  # nothing was written


def test_a_scheduler_without_dask_installed_says_which_extra_to_install(monkeypatch, tmp_path):
    import sys

    monkeypatch.setitem(sys.modules, "distributed", None)  # as if the cluster extra were not installed
    result = runner.invoke(app, scan_on_an_unreachable_scheduler(tmp_path))
    assert result.exit_code == 2 and "pip install -e .[cluster]" in result.output
