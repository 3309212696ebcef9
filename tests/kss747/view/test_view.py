"""``kss747 view``: the page of a saved flight holds every frame of what it shows (the program's
words exactly, the rest as float32), fetches nothing, stays under 10 MB for a flight-hour, and
every bad input is one ``Error:`` line with nothing written (docs/view.md). The page in a
browser: ``tests/kss747/view/test_view_browser.py``."""
from __future__ import annotations

import io
import json
import re
import zipfile

import numpy as np
import pytest
from click.testing import CliRunner

from helpers.views import achieved, arrays, saved_flight, view, with_arrays
from kss747 import harness
from kss747 import platform as pf
from kss747 import variables as V
from kss747.cli import cli
from kss747.view import channels, flightfile, packing, page_data, page_html, read_flight

SIZE_BOUND = 10 * 2**20
"""bytes: the largest page of a flight-hour (docs/view.md: under 10 MB)."""


@pytest.fixture(scope="module")
def flight_file(tmp_path_factory):
    return saved_flight(tmp_path_factory.mktemp("view") / "aileron.npz")


def page_json(text: str) -> dict:
    """The data object inside a page, as the page reads it."""
    found = re.search(r'<script type="application/json" id="kss-data">(.*?)</script>', text,
                      re.S)
    return json.loads(found.group(1))


def test_the_page_holds_every_frame_words_exactly_the_rest_as_float32(flight_file):
    saved = read_flight(str(flight_file))
    data = page_data(saved, "f.npz")
    series = packing.unpack_series(data["series"])
    a = arrays(flight_file)
    assert data["series"]["frames"] == 400 == len(a["t"])
    for s in V.MOTION_BLOCK + ("MROLLMD", "SROLLDD", "MYAWDD"):
        np.testing.assert_array_equal(series[s], a[s])          # bit for bit
    np.testing.assert_array_equal(series["in_VRR"], a["in_VRR"].astype(np.float32))
    np.testing.assert_array_equal(series["aircraft_roll"],
                                  np.arcsin(a["in_VSNRB"]).astype(np.float32))
    si = {s: a[s] for s in ("MXMDD", "MYMDD", "MZMDD", "MYAWSM", "MPITCHSM", "MROLLSM")}
    np.testing.assert_array_equal(series["cab_fy"],
                                  harness.cab_specific_force(si)[:, 1].astype(np.float32))
    # the legs the page computes from those poses are the file's
    poses = np.stack([series[s] for s in data["pose"]], axis=1)
    legs = np.stack([a[f"leg{i}"] for i in range(1, 7)], axis=1)
    np.testing.assert_allclose(pf.leg_lengths(poses), legs, rtol=0, atol=1e-12)
    assert data["achieved_pose"] is None and not data["info"]["achieved"]


def test_every_chart_draws_series_the_page_has(flight_file):
    data = page_data(read_flight(str(flight_file)), "f.npz")
    have = set(data["series"]["float32"]["names"]) | set(data["series"]["words"]["names"])
    have |= set(data["legs"])                       # the page's own transform of the poses
    drawn = [t["series"] for row in data["charts"] for c in row for t in c["traces"]]
    assert set(drawn) <= have and len(drawn) == 17 + 9 + 6   # rotational, x y z, legs
    titles = [c["title"] for row in data["charts"] for c in row]
    assert titles[0] == "roll attitude (phi)" and titles[-1].startswith("leg lengths")
    legs = data["charts"][-1][0]
    g = pf.default_geometry()
    assert legs["band"] == [g.leg_min, g.leg_max]


def test_the_limits_are_those_kss747_fly_reports(flight_file):
    saved = read_flight(str(flight_file))
    report = pf.check_limits(saved.poses)
    masks, summary = channels.limits(saved)
    assert summary["violations"] == len(report.violations) == 4   # the onset and the stop
    kinds = channels.KINDS
    for v in report.violations:
        items = summary["items"][v.kind]
        assert masks[f"limit_{v.kind}"][0][v.frame] & (1 << items.index(v.item))
    total = sum(int(np.count_nonzero(m)) for m, _ in masks.values())
    assert total == len({(v.frame, v.kind) for v in report.violations})
    first = summary["episodes"][0]
    assert kinds[first[0]] == "acceleration" and first[2] == 20 and "+200 deg/s^2" in first[4]


def test_achieved_motion_is_shown_beside_the_commanded(flight_file, tmp_path):
    path = with_arrays(tmp_path, flight_file, "ach.npz", achieved)
    data = page_data(read_flight(path), "ach.npz")
    assert data["info"]["achieved"] and data["achieved_pose"] == [
        f"achieved_{a}" for a in pf.AXES]
    series = packing.unpack_series(data["series"])
    a = arrays(path)
    np.testing.assert_array_equal(series["achieved_phi"], a["achieved_phi"].astype(np.float32))
    roles = [t["role"] for t in data["charts"][0][0]["traces"]]
    assert roles == ["aircraft", "simulator", "achieved"]
    assert [t["role"] for t in data["charts"][-1][0]["traces"]] == ["leg"] * 6 + ["achieved"] * 6


def test_a_flown_file_shows_the_achieved_motion_of_its_flight(tmp_path):
    """``kss747 fly --out`` saves the achieved motion (docs/motion-base.md#achieved): the page shows
    it."""
    path = saved_flight(tmp_path / "flown.npz", "aileron-step", 5.0, achieved_motion=True)
    data = page_data(read_flight(str(path)), "flown.npz")
    assert data["info"]["achieved"]
    series = packing.unpack_series(data["series"])
    poses = harness.fly("aileron-step", 5.0).achieved.poses
    np.testing.assert_array_equal(series["achieved_theta"], poses[:, 4].astype(np.float32))


def test_the_page_fetches_nothing(flight_file):
    text = page_html(read_flight(str(flight_file)))
    assert not re.search(r"(?:https?|ftp|wss?):", text, re.I)
    assert "default-src 'none'" in text                    # the page's own policy: no fetch
    code = text.split('id="kss-data">')[0] + text.split("</script>")[1]   # less the data
    for fetching in ("fetch(", "XMLHttpRequest", "import(", "WebSocket", "EventSource",
                     "sendBeacon", "@import", "url(", "Worker(", "window.open"):
        assert fetching not in code, fetching
    assert not re.search(r"<(?:link|img|iframe|object|embed|audio|video|source)\b[^>]*"
                         r"(?:src|href)=\"(?!data:)", text, re.I)
    assert not re.search(r"<script[^>]*\bsrc=", text, re.I)
    assert text.count("<script") == 2 and text.count("</script>") == 2


@pytest.mark.slow
def test_a_flight_hour_page_is_under_10_mb_and_keeps_every_frame(tmp_path):
    """The noisiest named scenario (``turbulence``: moderate turbulence, JSBSim) for an hour,
    as ``kss747 fly --out`` saves it (with the achieved motion)."""
    path = saved_flight(tmp_path / "hour.npz", "turbulence", 3600.0, achieved_motion=True)
    out = tmp_path / "hour.html"
    result = view(str(path), "-o", str(out))
    assert result.exit_code == 0, result.output
    size = out.stat().st_size
    assert 1_000_000 < size < SIZE_BOUND, size
    text = out.read_text(encoding="utf-8")
    assert not re.search(r"https?:", text, re.I)
    data = page_json(text)
    assert data["series"]["frames"] == data["info"]["frames"] == 72_000
    series = packing.unpack_series(data["series"])
    with np.load(path) as z:
        np.testing.assert_array_equal(series["MPITCHC"], z["MPITCHC"])
        np.testing.assert_array_equal(series["in_VPRD"], z["in_VPRD"].astype(np.float32))


def test_the_page_goes_next_to_the_flight_or_exactly_where_told(flight_file, tmp_path):
    src = tmp_path / "run.npz"
    src.write_bytes(flight_file.read_bytes())
    result = view(str(src))
    assert result.exit_code == 0, result.output
    assert (tmp_path / "run.html").is_file() and f"page written to {tmp_path / 'run.html'}" \
        in result.output
    result = view(str(src), "-o", str(tmp_path / "page"))
    assert result.exit_code == 0 and (tmp_path / "page").read_text().startswith("<!DOCTYPE")
    result = CliRunner().invoke(cli, ["view", str(src), "-o", "-"])
    assert result.exit_code == 0 and result.stdout.startswith("<!DOCTYPE html>")
    assert result.stdout.rstrip().endswith("</html>") and "page written" not in result.output


def _truncated(data: bytes) -> bytes:
    return data[: len(data) // 2]


def _member_flipped(data: bytes) -> bytes:
    buf = bytearray(data)
    at = buf.index(b"leg3.npy") + 200
    buf[at] ^= 0xFF                     # compressed data of a member: its CRC fails
    return bytes(buf)


@pytest.mark.parametrize("make, message", [
    (lambda p, f: p.write_text("t,MXC\n0,1\n"), "not a readable NPZ file"),
    (lambda p, f: p.write_bytes(_truncated(f.read_bytes())), "not a readable NPZ file"),
    (lambda p, f: p.write_bytes(_member_flipped(f.read_bytes())), "not a readable NPZ file"),
    (lambda p, f: p.write_bytes(b""), "not a readable NPZ file"),
    (lambda p, f: None, "cannot read saved flight: No such file or directory"),
])
def test_a_file_that_is_no_npz_is_one_error_line_and_nothing_written(flight_file, tmp_path,
                                                                     make, message):
    bad = tmp_path / "bad.npz"
    make(bad, flight_file)
    out = tmp_path / "page.html"
    out.write_text("old page")
    result = view(str(bad), "-o", str(out))
    assert result.exit_code == 1
    lines = result.output.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"Error: {bad}: ") and message in lines[0]
    assert out.read_text() == "old page" and sorted(p.name for p in tmp_path.iterdir()) == (
        ["bad.npz", "page.html"] if bad.exists() else ["page.html"])


def _scenario_file(a):   # a scenario file: the inputs, no meta
    for name in list(a):
        if name != "t" and not name.startswith("in_"):
            del a[name]


def _words_off(a):
    a["words_MROLLC"] = a["words_MROLLC"].copy()
    a["words_MROLLC"][7] += 1


def _legs_off(a):
    a["leg2"] = a["leg2"] + 1e-3


def _short(a):
    a["MYC"] = a["MYC"][:-1]


def _nan(a):
    a["in_VRR"] = a["in_VRR"].copy()
    a["in_VRR"][5] = np.nan


def _half_achieved(a):
    achieved(a)
    del a["achieved_leg4"]


@pytest.mark.parametrize("change, message", [
    (_scenario_file, "not a flight saved by kss747 fly --out (no 'meta' text array)"),
    (lambda a: a.update(meta=np.array('{"program": "other"}')), "names no 'KSS B-747"),
    (lambda a: a.update(meta=np.array("{not json")), "its meta is not JSON"),
    (lambda a: a.pop("leg3"), "no array 'leg3'"),
    (lambda a: a.pop("in_VSNRB"), "no array 'in_VSNRB'"),
    (lambda a: a.pop("words_SROLLDD"), "no array 'words_SROLLDD' of one uint16 word per frame"),
    (lambda a: a.update(words_MXC=a["words_MXC"][:9]), "no array 'words_MXC' of one uint16"),
    (lambda a: a.update(MZ=np.stack([a["MZ"]] * 2)), "array 'MZ': expected 400 numbers"),
    (lambda a: a.pop("t"), "no array 't' of frame times"),
    (lambda a: a.update(t=a["t"] * 2), "frame 1 is at 0.1 s, not 0.05 s"),
    (_short, "array 'MYC': expected 400 numbers (one per frame), got shape (399,)"),
    (_nan, "array 'in_VRR': nan at frame 5 is not finite"),
    (_words_off, "array 'MROLLC' at frame 7 is"),
    (_legs_off, "the commanded legs are not the packaged base's lengths of the commanded poses "
                "(leg 2 at frame 0"),
    (_half_achieved, "achieved motion incomplete: 'achieved_x' but no 'achieved_leg4'"),
])
def test_a_flight_file_that_is_damaged_or_incomplete_is_refused(flight_file, tmp_path, change,
                                                                message):
    bad = with_arrays(tmp_path, flight_file, "bad.npz", change)
    result = view(bad)
    assert result.exit_code == 1, result.output
    lines = result.output.splitlines()
    assert len(lines) == 1 and lines[0].startswith(f"Error: {bad}: "), lines
    assert message in lines[0], lines[0]
    assert not (tmp_path / "bad.html").exists()


def test_arrays_the_page_does_not_show_are_left_alone(flight_file, tmp_path):
    path = with_arrays(tmp_path, flight_file, "more.npz",
                       lambda a: a.update(flags=np.zeros((400, 6), bool), note=np.array("x")))
    assert view(path).exit_code == 0 and (tmp_path / "more.html").is_file()


def test_the_page_may_not_replace_its_flight(flight_file, tmp_path):
    src = tmp_path / "f.npz"
    src.write_bytes(flight_file.read_bytes())
    result = view(str(src), "-o", str(src))
    assert result.exit_code == 1 and "it is one of the input files" in result.output
    assert src.read_bytes() == flight_file.read_bytes()


def test_too_many_members_is_refused_before_they_are_read(tmp_path, monkeypatch):
    monkeypatch.setattr(flightfile, "MEMBERS", 3)
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as z:
        for name in "abcd":
            z.writestr(f"{name}.npy", b"")
    bad = tmp_path / "many.npz"
    bad.write_bytes(buffer.getvalue())
    result = view(str(bad))
    assert result.exit_code == 1 and "more than 3 members" in result.output
