"""Writes our aircraft variant ``B747-kss`` from the jsbsim package's ``aircraft/B747/B747.xml``.

``python tools/aircraft_variant.py`` (``main``) (re)writes
``kss747/aircraft/data/B747-kss/B747-kss.xml`` and its ``Systems/kss747-recorder.xml``; a test
holds the shipped files equal to what it writes. The variant is the package's file with, and
only with:
- its <fileheader> kept whole (author, licence, note: the file names the GPL; JSBSim itself is
  LGPL) and a comment saying what was changed and by whom;
- the mass_balance inertia rescaled and two ballast point masses added (``loading``);
- two <system> files loaded before its flight_control: ``kss747-pilots`` (the scripted pilots,
  hand-written) and ``kss747-recorder`` (``recorder.sums_xml``);
- the products q S and q S b that begin every aerodynamic coefficient formed once per step
  (``_hoist``), a speed-up that leaves every coefficient bit for bit the file's.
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
         whose weights each flown scenario sets (kss747.aircraft.loading), the kss747
         pilot and recorder systems, and q S and q S b formed once per step for the
         aerodynamic coefficients (the same products in the same order: the same values).
         The file header above, its licence and its note are the original's and apply to
         this file. -->
"""


def _source() -> str:
    return (Path(jsbsim.get_default_root_dir()) / "aircraft" / "B747" / "B747.xml").read_text()


def _pointmass(name: str, where: tuple[float, float, float]) -> str:
    x, y, z = where
    return (f'        <pointmass name="{name}">\n'
            '            <weight unit="LBS"> 0 </weight>\n'
            f'            <location unit="IN"> <x> {x:.1f} </x> <y> {y:.1f} </y> '
            f"<z> {z:.1f} </z> </location>\n        </pointmass>\n")


_Q_S = r"<property>aero/qbar-psf</property>\s*<property>metrics/Sw-sqft</property>"
_HOISTED = """
        <!-- kss747: q S and q S b once per step; each coefficient below multiplies on from
             them in the file's order (JSBSim's product runs left to right from 1) -->
        <function name="kss/aero/qS">
            <product> <property>aero/qbar-psf</property> <property>metrics/Sw-sqft</property>
            </product>
        </function>
        <function name="kss/aero/qSb">
            <product> <property>kss/aero/qS</property> <property>metrics/bw-ft</property>
            </product>
        </function>
"""


def _hoist(text: str) -> str:
    """Every coefficient of <aerodynamics> begins with qbar x Sw (x bw in roll and yaw): read
    those products, formed once per step by two pre-functions, instead."""
    head, rest = text.split("    <aerodynamics>\n", 1)
    aero, tail = rest.split("    </aerodynamics>", 1)
    aero, nb = re.subn(_Q_S + r"\s*<property>metrics/bw-ft</property>",
                       "<property>kss/aero/qSb</property>", aero)
    aero, ns = re.subn(_Q_S, "<property>kss/aero/qS</property>", aero)
    assert (nb, ns) == (9, 17) and "qbar-psf" not in aero, (nb, ns)
    return head + "    <aerodynamics>\n" + _HOISTED + aero + "    </aerodynamics>" + tail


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
    return _hoist(text.replace("    <flight_control", systems + "    <flight_control", 1))


def texts() -> dict[Path, str]:
    """Every generated file of the variant, by path."""
    return {DATA / NAME / f"{NAME}.xml": variant_xml(),
            DATA / NAME / "Systems" / "kss747-recorder.xml": recorder.sums_xml()}


def write_variant() -> None:
    for path, text in texts().items():
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text)
        print(path)
