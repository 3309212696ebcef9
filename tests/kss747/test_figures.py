"""The figures answer the question (kss747.flight_plots, kss747.plots): read back from the
matplotlib objects - each line's data and label, the grid, the violation markers - never
from pixels."""
from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from click.testing import CliRunner
from matplotlib.figure import Figure

from kss747 import channels, flight_plots, harness, plots
from kss747.cli import cli
from kss747.platform import AXES

DEG = 180 / math.pi
WINDOW = (0.5, 8.0)


@pytest.fixture(scope="module")
def flight():
    return harness.fly("aileron-step", 12.0)


def lines_of(fig: Figure) -> dict[str, dict[str, object]]:
    """{panel title: {line label: line}}."""
    return {ax.get_title(): {ln.get_label(): ln for ln in ax.get_lines()} for ax in fig.axes}


def marks(ax) -> list:
    return [ln for ln in ax.get_lines() if ln.get_label() == flight_plots.VIOLATION["label"]]


def test_a_plot_returns_its_figure_and_writes_only_to_a_given_path(flight, tmp_path,
                                                                    monkeypatch):
    monkeypatch.chdir(tmp_path)
    for layout in flight_plots.LAYOUTS:
        fig = flight_plots.plot_flight(None, flight, layout=layout)
        assert isinstance(fig, Figure) and fig.axes
    assert list(tmp_path.iterdir()) == []
    fig = flight_plots.plot_flight(tmp_path / "f.svg", flight)
    assert isinstance(fig, Figure) and (tmp_path / "f.svg").read_bytes().startswith(b"<?xml")


def test_every_panel_has_a_grid_and_plain_names_with_the_symbol(flight):
    fig = flight_plots.plot_flight(None, flight)
    for ax in fig.axes:
        assert ax.get_xgridlines() and all(g.get_visible() for g in ax.get_xgridlines())
    panels = lines_of(fig)
    roll = panels["roll attitude"]
    assert "simulator bank (MROLLC)" in roll and "aircraft bank (phi)" in roll
    np.testing.assert_allclose(roll["simulator bank (MROLLC)"].get_ydata(),
                               flight.si["MROLLC"] * DEG)
    labels = {label for p in panels.values() for label in p if not label.startswith("_")}
    bare = [label for label in labels if "(" not in label and label != "stroke end"
            and "speed" not in label]
    assert bare == []                 # no bare program symbol (MROLLC) as a legend


def test_the_heading_is_unwrapped(flight):
    """A heading crossing north (JSBSim's psi in [0, 360) deg) is drawn without its jump."""
    a = dict(flight.history.aircraft)
    a["psi"] = np.mod(a["psi"] - math.radians(5), 2 * math.pi)        # crosses 0 at ~5 deg
    assert np.abs(np.diff(a["psi"])).max() * DEG > 300                 # the raw data jumps
    f = dataclasses.replace(flight, history=dataclasses.replace(flight.history, aircraft=a))
    heading = lines_of(flight_plots.plot_flight(None, f))["yaw attitude"]
    y = heading["aircraft heading (psi), change from the start"].get_ydata()
    assert np.abs(np.diff(y)).max() < 1.0
    np.testing.assert_allclose(y, (flight.history.aircraft["psi"]
                                   - flight.history.aircraft["psi"][0]) * DEG, atol=1e-9)


def test_six_legs_are_told_apart(flight):
    fig = flight_plots.plot_flight(None, flight)
    legs = next(ax for ax in fig.axes if ax.get_title().startswith("legs"))
    achieved = [ln for ln in legs.get_lines() if ln.get_label().startswith("achieved leg")]
    assert len(achieved) == 6
    assert len({(ln.get_color(), str(ln.get_linestyle())) for ln in achieved}) == 6
    assert len({ln.get_label() for ln in legs.get_legend().get_lines()}) >= 6
    for i, ln in enumerate(achieved):
        np.testing.assert_array_equal(ln.get_ydata(), flight.achieved.legs[:, i])


def test_the_limit_check_quantity_is_drawn_and_each_violation_marked(flight):
    """fly reports a commanded roll acceleration of about 200 deg/s^2 over its 20 deg/s^2
    limit: the figure draws that quantity (the check's own array) and marks each violation
    at its time and value."""
    over = [v for v in flight.limits.violations if v.kind == "acceleration"]
    assert over and all(v.item == "phi" for v in over)
    assert max(abs(v.value) for v in over) * DEG > 150
    fig = flight_plots.plot_flight(None, flight)
    ax = next(a for a in fig.axes if a.get_title().startswith("commanded acceleration"))
    (marked,) = marks(ax)
    np.testing.assert_allclose(marked.get_xdata(), [v.time for v in over])
    np.testing.assert_allclose(marked.get_ydata(), [v.value / 20 * DEG * 100 for v in over])
    bank = [ln for ln in ax.get_lines() if ln.get_label() == "bank (phi)"][0]
    np.testing.assert_allclose(bank.get_ydata(), flight.limits.accelerations[:, 5] * DEG / 20
                               * 100)
    fig1 = flight_plots.plot_fig1(None, flight)
    panel = lines_of(fig1)["roll acceleration, as checked (dashed: Table 1)"]
    np.testing.assert_allclose(panel["commanded roll acceleration, as checked (MROLLC)"]
                               .get_ydata(), flight.limits.accelerations[:, 5] * DEG)
    np.testing.assert_allclose(panel[flight_plots.VIOLATION["label"]].get_xdata(),
                               [v.time for v in over])
    np.testing.assert_allclose(panel[flight_plots.VIOLATION["label"]].get_ydata(),
                               [v.value * DEG for v in over])
    assert set(lines_of(fig1)["roll acceleration"]) >= {
        "aircraft roll acceleration (pdot)", channels.label("SROLLDD")}


def test_a_window_draws_only_its_frames(flight):
    fig = flight_plots.plot_flight(None, flight, window=WINDOW)
    inside = flight.t[(flight.t >= WINDOW[0]) & (flight.t <= WINDOW[1])]
    for ax in fig.axes:
        for ln in ax.get_lines():
            x = np.asarray(ln.get_xdata(), float)
            if len(x) > 2 and ln.get_label() != flight_plots.VIOLATION["label"]:
                np.testing.assert_array_equal(x, inside)
    before = [v for v in flight.limits.violations if v.time < WINDOW[0] or v.time > WINDOW[1]]
    kept = [v for v in flight.limits.violations if v not in before]
    ax = next(a for a in fig.axes if a.get_title().startswith("commanded acceleration"))
    assert len(marks(ax)[0].get_xdata()) == len([v for v in kept if v.kind == "acceleration"])


def test_compare_panels_are_named_windowed_and_gridded():
    t = np.arange(100) * 0.05
    x = np.sin(t)
    panel = plots.ComparePanel("MROLLC", "rad", x, x, None, x * 0, 1.0)
    fig = plots.plot_compare(None, t, [panel], "title", window=(1.0, 2.0))
    assert fig.axes[0].get_title() == "simulator bank (MROLLC)"
    assert all(np.min(ln.get_xdata()) >= 1.0 and np.max(ln.get_xdata()) <= 2.0
               for ln in fig.axes[0].get_lines())
    assert all(g.get_visible() for ax in fig.axes for g in ax.get_xgridlines())


def test_every_plotted_channel_has_one_name():
    for key in (*AXES, "MROLLC", "phi", "fx_station", "cab_fx", "achieved_leg1", "SXDD"):
        assert channels.label(f"achieved_{key}" if key in AXES else key).endswith(")")
    assert channels.unit("MROLLC") == "rad" and channels.unit("cab_fy") == "m/s^2"


@pytest.mark.parametrize("window, message", [
    ("8:2", "the end 2 is not after the start 8"),
    ("0:1.5", "ends after the flight's 1 s"),
    ("a:1", "'a' is not a decimal number"),
    ("-1:0.5", "is not in the range"),
    ("0.5", "is not T0:T1"),
])
def test_a_bad_window_is_a_located_usage_error(window, message, tmp_path):
    r = CliRunner().invoke(cli, ["fly", "--scenario", "rest", "--seconds", "1", "--plot",
                                  str(tmp_path / "p.png"), "--window", window])
    assert r.exit_code == 2 and "'--window'" in r.output and message in r.output, r.output
    assert "Traceback" not in r.output and not (tmp_path / "p.png").exists()


@pytest.mark.parametrize("command", [["fly", "--seconds", "1"], ["compare", "--scenario",
                                                                   "rest", "--seconds", "1"]])
def test_a_window_without_a_plot_is_refused(command):
    r = CliRunner().invoke(cli, [*command, "--window", "0:1"])
    assert r.exit_code == 2 and "give --plot too" in r.output


def test_fly_draws_the_window_and_the_fig1_layout(tmp_path):
    path = tmp_path / "f.png"
    r = CliRunner().invoke(cli, ["fly", "--scenario", "aileron-step", "--seconds", "3",
                                  "--plot", str(path), "--window", "0.5:2", "--layout",
                                  "fig1"])
    assert r.exit_code == 0, r.output
    assert path.read_bytes().startswith(b"\x89PNG")


@pytest.mark.parametrize("kwargs, message", [
    ({"window": (2.0, 1.0)}, "t0 < t1"), ({"window": (0.0, float("nan"))}, "t0 < t1"),
    ({"window": "0:1"}, "must be numbers"), ({"window": (1.0, 2.0, 3.0)}, "t0 < t1"),
    ({"layout": "fig2"}, "layout must be one of full, fig1"),
])
def test_the_python_api_checks_window_and_layout(flight, kwargs, message):
    from kss747.errors import Kss747Error
    with pytest.raises(Kss747Error, match=message):
        flight.plot(**kwargs)


def test_the_platform_figure_is_returned_too(tmp_path, monkeypatch):
    from kss747 import platform as pf
    monkeypatch.chdir(tmp_path)
    fig = pf.plot_geometry(None)
    assert isinstance(fig, Figure) and len(fig.axes) == 15 and list(tmp_path.iterdir()) == []
