"""Where a flown scenario's time goes: instructions per 1/120 s step, by part, under callgrind.

    python tools/bench/aircraft_cost.py [--steps 2400] [--names takeoff,roll]

Needs valgrind (``callgrind``, ``callgrind_control``, ``callgrind_annotate``). Instruction
counts do not depend on the machine's load, so they compare parts and versions where wall
times on a shared machine cannot; a step's time is roughly proportional to its count. Per
scenario, each in its own process with instrumentation switched on only around ``--steps``
steps taken after the scenario's start (load, trim, settle are not counted):
- ``stock``: JSBSim's own aircraft/B747 at the scenario's initial condition and trim (no
  systems, its file's weight): the library's work for this airframe;
- ``variant``: our B747-kss started as the scenario starts it (loading, trim, atmosphere
  settings such as turbulence), its systems loaded but off (``kss/on`` = 0);
- ``calm``: ``variant`` without the scenario's atmosphere settings (the turbulence's cost);
- ``engaged``: ``variant`` with the pilots and the recorder on (``pilots.engage``);
- ``flown``: ``engaged`` as ``Flight.fly`` runs it, with the reads once a frame (Python).
The table gives each per step, and the inclusive count of JSBSim's models and of the
ground callback (the terrain height, asked for by every gear unit and the AGL properties) in
``engaged``.
"""
from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile

from kss747.aircraft import SECONDS

MODES = ("stock", "variant", "calm", "engaged", "flown")
PARTS = {"FGFCS::Run": "systems", "FGAerodynamics::Run": "aero", "FGPropagate::Run": "propag",
         "FGPropulsion::Run": "engines", "FGGroundReactions::Run": "gear",
         "FGAtmosphere::Run": "atmos", "FGAuxiliary::Run": "aux",
         "FGFDMExec::LoadInputs": "inputs", "FGDefaultGroundCallback::GetAGLevel": "terrain"}
"""JSBSim functions counted inclusively (the FCS runs the aircraft's flight_control and our
systems; the inputs are copied between models, asking for the height above ground 4 times a
step; the terrain height is asked for there, by each of the 3 gear units and by our pilots)."""


def _start(mode: str, name: str):
    """The JSBSim session of ``mode`` for scenario ``name``, ready to step."""
    import jsbsim

    from kss747.aircraft import pilots, plans
    from kss747.aircraft.model import DT, Session, _quiet

    plan = plans.plan_of(name, {})
    if mode == "stock":
        with _quiet():
            fdm = jsbsim.FGFDMExec(jsbsim.get_default_root_dir())
            fdm.set_debug_level(0)
            fdm.load_model("B747")
        fdm.set_dt(DT)
        for prop, value in {**plan.trim.ic, **plan.trim.controls}.items():
            fdm[prop] = value
        fdm.run_ic()
        fdm["propulsion/set-running"] = -1
        if plan.trim.mode is not None:
            with _quiet():
                fdm.do_trim(plan.trim.mode)
        return fdm, None
    flight = Session(plan.seed)
    s0 = flight.start(plan.trim, plan.load, {} if mode == "calm" else plan.settings)
    if mode in ("engaged", "flown"):
        pilots.engage(flight.fdm, s0, plan.script, plan.loops)
    return flight.fdm, flight


def child(mode: str, name: str, steps: int) -> None:
    """Under callgrind with instrumentation off: start, then count ``steps`` steps only."""
    fdm, flight = _start(mode, name)
    for _ in range(120):
        fdm.run()
    pid = str(os.getpid())
    subprocess.run(["callgrind_control", "-i", "on", pid], stdout=subprocess.DEVNULL)
    if mode == "flown":
        flight.fly(steps // 6)
    else:
        run = fdm.run
        for _ in range(steps):
            run()
    subprocess.run(["callgrind_control", "-i", "off", pid], stdout=subprocess.DEVNULL)


def count(mode: str, name: str, steps: int, out: str) -> int:
    done = subprocess.run(["valgrind", "--tool=callgrind", "--instr-atstart=no",
                           f"--callgrind-out-file={out}", sys.executable, __file__, "--child",
                           mode, name, str(steps)], capture_output=True, text=True, check=True)
    return int(re.search(r"Collected : (\d+)", done.stderr).group(1))


def parts(out: str) -> dict[str, int]:
    """Inclusive instructions of each of ``PARTS`` in a callgrind file."""
    text = subprocess.run(["callgrind_annotate", "--inclusive=yes", "--threshold=100", out],
                          capture_output=True, text=True, check=True).stdout
    found = {}
    for line in text.splitlines():
        for part in PARTS:
            if f"JSBSim::{part}(" in line and part not in found:
                found[part] = int(line.split()[0].replace(",", ""))
    return found


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=2400)
    ap.add_argument("--names", default=",".join(SECONDS))
    ap.add_argument("--child", nargs=3, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        child(args.child[0], args.child[1], int(args.child[2]))
        return
    n = args.steps
    print("instructions per 1/120 s step (thousands)")
    print(f"{'scenario':11s} " + " ".join(f"{m:>8s}" for m in MODES) + "   engaged: "
          + " ".join(f"{p:>7s}" for p in PARTS.values()))
    with tempfile.TemporaryDirectory() as tmp:
        for name in args.names.split(","):
            counts = {m: count(m, name, n, f"{tmp}/{m}.{name}") / n for m in MODES}
            split = parts(f"{tmp}/engaged.{name}")
            print(f"{name:11s} " + " ".join(f"{counts[m] / 1e3:8.1f}" for m in MODES)
                  + " " * 12 + " ".join(f"{split.get(p, 0) / n / 1e3:7.1f}" for p in PARTS),
                  flush=True)


if __name__ == "__main__":
    main()
