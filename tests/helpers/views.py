"""Saved flights and their pages for the kss747 view tests (test_view, test_view_browser)."""
from __future__ import annotations

import numpy as np
from click.testing import CliRunner

from kss747 import harness
from kss747 import platform as pf
from kss747 import variables as V
from kss747.cli import cli


def view(*args):
    return CliRunner().invoke(cli, ["view", *args])


def saved_flight(path, scenario="aileron-step", seconds=20.0, achieved_motion=False):
    """A flight as ``kss747 fly --out`` saves it; without ``achieved_motion`` its ``achieved_``
    arrays left out (a file of an older ``fly``, or of another tool)."""
    path.write_bytes(harness.npz_bytes(harness.fly(scenario, seconds)))
    if not achieved_motion:
        a = arrays(path)
        np.savez(path, **{n: x for n, x in a.items() if not n.startswith("achieved_")})
    return path


def arrays(path) -> dict:
    with np.load(path, allow_pickle=False) as z:
        return {n: z[n] for n in z.files}


def with_arrays(tmp_path, source, name, change) -> str:
    """A copy of the flight file ``source`` as ``name``, its arrays through ``change``."""
    a = arrays(source)
    change(a)
    out = tmp_path / name
    np.savez(out, **a)
    return str(out)


def achieved(a: dict) -> None:
    """Achieved motion for a test: the commands two frames late, their legs."""
    poses = np.stack([a[s] for s in V.MOTION_BLOCK], axis=1)
    late = np.vstack([poses[:1], poses[:1], poses[:-2]])
    legs = pf.leg_lengths(late)
    for i, axis in enumerate(pf.AXES):
        a[f"achieved_{axis}"] = late[:, i]
    for i in range(6):
        a[f"achieved_leg{i + 1}"] = legs[:, i]
