"""Writes our aircraft variant ``B747-kss`` from the jsbsim package's ``aircraft/B747/B747.xml``.

``python tools/aircraft_variant.py`` (``main``) (re)writes
``kss747/aircraft/data/B747-kss/B747-kss.xml`` and its ``Systems/kss747-recorder.xml``; a test
holds the shipped files equal to what it writes. The variant is the package's file with, and
only with:
- its <fileheader> kept whole (author, licence, note: the file names the GPL; JSBSim itself is
  LGPL) and a comment saying what was changed and by whom;
- the mass_balance inertia rescaled and two ballast point masses added (``loading``);
- two <system> files loaded before its flight_control: ``kss747-pilots`` (the scripted pilots,
  hand-written) and ``kss747-recorder`` (``recorder.sums_xml``).
"""
from __future__ import annotations

import re
from pathlib import Path

import jsbsim

from kss747.aircraft import loading, recorder

NAME = "B747-kss"
"""The variant's JSBSim model name (directory and file name)."""
DATA = Path(__file__).parent / "data"
"""JSBSim's aircraft path for the variant: ``DATA / NAME / (NAME + '.xml')``."""

_NOTE = """
    <!-- kss747 variant (kss747.aircraft.variant, generated: do not edit): JSBSim's
         aircraft/B747/B747.xml (jsbsim {version}) with its inertia rebased for two ballast
         point masses at Heffley & Jewell's roll radius of gyration (NASA CR-2144),
         whose weights each flown scenario sets (kss747.aircraft.loading), and the kss747
         pilot and recorder systems. The file header above, its licence and its note are the
         original's and apply to this file. -->
"""


def _source() -> str:
    return (Path(jsbsim.get_default_root_dir()) / "aircraft" / "B747" / "B747.xml").read_text()


def _pointmass(name: str, where: tuple[float, float, float]) -> str:
    x, y, z = where
    return (f'        <pointmass name="{name}">\n'
            '            <weight unit="LBS"> 0 </weight>\n'
            f'            <location unit="IN"> <x> {x:.1f} </x> <y> {y:.1f} </y> '
            f"<z> {z:.1f} </z> </location>\n        </pointmass>\n")


def variant_xml() -> str:
    """The variant's aircraft file."""
    text = _source()
    text = text.replace('name="B747-400"', f'name="{NAME}"', 1)
    text = text.replace("    </fileheader>\n",
                        "    </fileheader>\n" + _NOTE.format(version=jsbsim.__version__), 1)
    for axis, value in loading.base_inertia().items():
        text, n = re.subn(rf"(<{axis} unit=\"SLUG\*FT2\">)[^<]*(</{axis}>)",
                          rf"\g<1> {value:.6g} \g<2>", text, count=1)
        assert n == 1, axis
    masses = "".join(_pointmass(n, w) for n, w in zip(loading.BALLAST,
                                                      loading.ballast_locations()))
    text = text.replace("    </mass_balance>", masses + "    </mass_balance>", 1)
    systems = ('    <system file="kss747-pilots"/>\n    <system file="kss747-recorder"/>\n')
    return text.replace("    <flight_control", systems + "    <flight_control", 1)


def texts() -> dict[Path, str]:
    """Every generated file of the variant, by path."""
    return {DATA / NAME / f"{NAME}.xml": variant_xml(),
            DATA / NAME / "Systems" / "kss747-recorder.xml": recorder.sums_xml()}


def main() -> None:
    for path, text in texts().items():
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        print(path)
