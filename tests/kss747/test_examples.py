"""The examples in docs/examples run as a reader would run them, and say what they show."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[2] / "docs" / "examples"


def test_first_flight_flies_summarises_draws_and_tabulates(tmp_path):
    pytest.importorskip("pandas")
    run = subprocess.run([sys.executable, str(EXAMPLES / "first_flight.py"), str(tmp_path)],
                         capture_output=True, text=True, timeout=900, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    out = run.stdout.splitlines()
    assert out[0] == "<Flight 'aileron-step': 240 frames x 50 ms = 12 s, fast engine>"
    assert "panels: roll attitude, roll rate, roll acceleration" in out
    assert "240 frames x 184 columns; bank in rad:" in out
    assert (tmp_path / "first_flight.png").read_bytes().startswith(b"\x89PNG")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["first_flight.png"]
