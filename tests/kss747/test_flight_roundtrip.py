"""Files that round-trip and results a notebook can show: a saved flight (--out, --csv) carries
every channel its figure draws with units and flies again to the same words; the flight as a
DataFrame; short text and HTML reprs (kss747.notebook)."""
from __future__ import annotations

import json
import re
import sys

import numpy as np
import pytest
from click.testing import CliRunner

from kss747 import compare, flight_plots, harness, kinematic_scenarios, notebook, omct
from kss747 import timing_report as tr
from kss747.cli import cli
from kss747.errors import MissingExtraError
from kss747.platform import AXES
from sigma2.timing import DEFAULT_TIMING


@pytest.fixture(scope="module")
def saved(tmp_path_factory):
    """aileron-step (with the aircraft's channels) flown 3 s and saved both ways."""
    d = tmp_path_factory.mktemp("saved")
    r = CliRunner().invoke(cli, ["fly", "--scenario", "aileron-step", "--seconds", "3",
                                  "--out", str(d / "f.npz"), "--csv", str(d / "f.csv")])
    assert r.exit_code == 0, r.output
    return d


@pytest.mark.parametrize("name", ["f.npz", "f.csv"])
def test_a_saved_flight_flies_again_to_the_same_words(saved, name):
    again = saved / f"again-{name}.npz"
    r = CliRunner().invoke(cli, ["fly", "--scenario", str(saved / name), "--out", str(again)])
    assert r.exit_code == 0, r.output
    first, second = np.load(saved / "f.npz"), np.load(again)
    words = [k for k in first.files if k.startswith("words_")] + ["input_words",
                                                                  "input_addresses"]
    assert len(words) > 100
    for key in words:
        np.testing.assert_array_equal(second[key], first[key], err_msg=key)
    for key in ("phi", "p", "pdot", "fx_station"):     # the aircraft's channels travel too
        np.testing.assert_array_equal(second[key], first[key], err_msg=key)


def test_the_files_carry_every_channel_the_figure_draws_with_units(saved):
    f = harness.fly("aileron-step", 3.0)
    cols = harness.columns(f)
    drawn = {m.group(1) for ax in flight_plots.plot_flight(None, f).axes
             for ln in ax.get_lines() for m in [re.search(r"\(([A-Za-z_0-9]+)\)$",
                                                          ln.get_label())] if m}
    assert {"MROLLC", "phi", "fx_station", "cab_fx", "achieved_fx", "achieved_leg6",
            "leg1"} <= drawn
    drawn -= {*AXES, "check_limits"}           # the limit check's arrays, its marks
    assert drawn <= set(cols), drawn - set(cols)
    npz = np.load(saved / "f.npz")
    units = json.loads(str(npz["meta"]))["units"]
    lines = (saved / "f.csv").read_text().splitlines()
    header = lines[2].split(",")
    csv_units = dict(zip(header, lines[1].removeprefix("# units,").split(",")))
    for key in drawn:
        assert key in npz.files and key in header
        assert units[key] == csv_units[key] == cols[key][0], key
    assert units["cab_fz"] == "m/s^2" and units["phi"] == "rad" and units["in_MFXWB"] == "g"
    np.testing.assert_array_equal(npz["cab_fy"], f.cab_specific_force[:, 1])


def test_a_file_with_in_columns_and_an_unknown_input_is_still_refused(tmp_path, saved):
    lines = (saved / "f.csv").read_text().splitlines()
    lines[2] = lines[2].replace(",in_MFXWB,", ",in_NOPE,")            # the header row
    (tmp_path / "bad.csv").write_text("\n".join(lines))
    r = CliRunner().invoke(cli, ["fly", "--scenario", str(tmp_path / "bad.csv")])
    assert r.exit_code == 1 and "bad.csv:3: unknown column NOPE" in r.output, r.output


def test_to_dataframe_has_every_column_and_its_units(monkeypatch):
    pd = pytest.importorskip("pandas")
    f = harness.fly("aileron-step", 1.0)
    df = f.to_dataframe()
    cols = harness.columns(f)
    assert isinstance(df, pd.DataFrame) and df.index.name == "t" and len(df) == f.frames
    assert list(df.columns) == [c for c in cols if c != "t"]
    assert df.attrs["units"] == {k: u for k, (u, _) in cols.items()}
    np.testing.assert_array_equal(df["MROLLC"].to_numpy(), f.si["MROLLC"])
    monkeypatch.setitem(sys.modules, "pandas", None)
    with pytest.raises(MissingExtraError, match=r"pip install 'sigma2-kss747\[pandas\]'"):
        f.to_dataframe()


def short(obj) -> str:
    text = repr(obj)
    lines = text.splitlines()
    assert len(lines) <= notebook.MAX_LINES and max(map(len, lines)) <= notebook.WIDTH, text
    html = obj._repr_html_()
    assert html.startswith("<div>") and "<table>" in html and len(html) < 5000
    return text


def test_flight_and_history_have_a_short_repr():
    f = harness.fly("aileron-step", 10.0)
    text = short(f)
    assert text.startswith("<Flight 'aileron-step': 200 frames") and "4 violation(s)" in text
    assert short(f.history).startswith("<History: 200 frames")
    assert len(text) < 2000


def test_the_reports_have_a_short_repr():
    c = compare.compare_scenario(kinematic_scenarios.KINEMATIC["rest"], 1.0)
    assert short(c).startswith("<ScenarioComparison 'rest': 20 frames")
    r = tr.from_flight(harness.fly("rest", 1.0, profile=True), DEFAULT_TIMING)
    assert "MAINMN1" in short(r)
    h = np.exp(1j * np.linspace(0, 1, 3)) * 2
    result = omct.OmctResult((0.1, 1.0, 10.0), {n: {"emulated": omct.FrequencyResponse(h, h * 0)}
                                            for n in omct.TESTS}, 1.0, {})
    text = short(result)
    assert "test 10" in text and "gain 2 .. 2" in text
