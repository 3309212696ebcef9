"""Printable names (docs/reliability.md#names): a name that is not text - a file name that is not
UTF-8 (Python decodes byte FF as ``\\udcff``), a geometry name with ``\\udcff`` in its JSON - is
shown escaped (``sigma2.text.printable``, the one place) in plot titles and in what the commands
print; nothing crashes (matplotlib's text layout and a strict UTF-8 standard output both refused
it)."""
from __future__ import annotations

import json
import os
from pathlib import Path

import pytest
from click.testing import CliRunner

from kss747.cli import cli
from sigma2.text import printable

REPO = Path(__file__).resolve().parents[3]
NAME = os.fsdecode(b"b\xffse.csv")            # 'b\udcffse.csv'


def test_printable_escapes_only_what_is_not_text():
    assert printable("b\udcffse \ud800") == "b\\udcffse \\ud800"
    assert printable("plain, é and ∞") == "plain, é and ∞"


@pytest.fixture
def odd_scenario(scenario_csv, tmp_path):
    """A scenario file whose name is not UTF-8."""
    path = scenario_csv("plain.csv")
    try:
        os.rename(path, tmp_path / NAME)
    except (OSError, UnicodeEncodeError):
        pytest.skip("this file system takes UTF-8 names only")
    return tmp_path / NAME


@pytest.mark.parametrize("suffix", [".png", ".pdf", ".svg"])
def test_fly_draws_and_prints_a_scenario_file_whose_name_is_not_utf8(tmp_path, odd_scenario,
                                                                    suffix):
    plot = tmp_path / f"fly{suffix}"
    result = CliRunner().invoke(cli, ["fly", "--scenario", str(odd_scenario), "--plot",
                                       str(plot)])
    assert result.exit_code == 0, result.output
    assert "b\\udcffse.csv" in result.stdout and plot.stat().st_size > 1000


def test_compare_and_timing_print_it_too(tmp_path, odd_scenario):
    plots = tmp_path / "plots"
    plots.mkdir()
    result = CliRunner().invoke(cli, ["compare", "--scenario", str(odd_scenario), "--seconds",
                                       "0.5", "--plot", str(plots)])
    assert result.exit_code == 0 and "b\\udcffse.csv" in result.stdout, result.output
    assert [p.stat().st_size > 1000 for p in plots.iterdir()] == [True]
    result = CliRunner().invoke(cli, ["timing", "--scenario", str(odd_scenario), "--seconds",
                                       "0.5"])
    assert result.exit_code == 2 and "0.8" in result.output       # (timing: 16 frames at least)


@pytest.mark.parametrize("suffix", [".png", ".pdf", ".svg"])
def test_a_geometry_named_with_a_lone_surrogate_is_drawn_and_described(tmp_path, suffix):
    geometry = json.loads((REPO / "kss747" / "data" / "kss747_base.json").read_text())
    geometry["name"] = "b\udcffse"
    path = tmp_path / "g.json"
    path.write_text(json.dumps(geometry))                       # "b\udcffse" as a JSON escape
    plot = tmp_path / f"g{suffix}"
    result = CliRunner().invoke(cli, ["platform", "--geometry", str(path), "--plot", str(plot)])
    assert result.exit_code == 0, result.output
    assert result.stdout.startswith("b\\udcffse") and plot.stat().st_size > 1000
    as_json = CliRunner().invoke(cli, ["platform", "--geometry", str(path), "--json"])
    assert as_json.exit_code == 0 and json.loads(as_json.stdout)["name"] == "b\udcffse"
