"""docs/how-to-change.md#habits: no two public things with one name.
``tools/public_names.py`` lists the public ``def``/``class`` names that more than one module of
sigma2 and kss747 defines; the ones left today are ``ALLOWED`` (mostly a module's verb called
through its module: ``omct.run``, ``washout.run``), and this test fails on any new one, and on
an allowed one that is gone (so that the list only shrinks)."""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import public_names  # noqa: E402

ALLOWED = frozenset("""
OutputSet Parameter Plan Response Result Row Symbol Tables achieved address as_json
assemble_lines body_rates cache_directory check check_output clear compare describe encode
execute fails_cleanly fit flight fly format_text gains held image_text limit link main names
parameters parse plot results return_to_ground run signed table text unpack
""".split())
"""Names defined in several modules when the rule came; Flight, Run, csv_text and
written were made one each (aircraft.model.Session, reference.ModelRun, sweep.table_csv,
cli.common.note_written)."""


def test_no_new_public_name_is_defined_twice():
    twins = public_names.collisions()
    assert not set(twins) - ALLOWED, {n: twins[n] for n in set(twins) - ALLOWED}
    assert not ALLOWED - set(twins), sorted(ALLOWED - set(twins))   # fixed: drop it here


def test_the_script_finds_a_twin(tmp_path):
    for package in ("sigma2", "kss747"):
        (tmp_path / package).mkdir()
    (tmp_path / "sigma2" / "a.py").write_text("def thing():\n    pass\n\n\ndef _own():\n    pass\n")
    (tmp_path / "kss747" / "b.py").write_text("class thing:\n    pass\n\n\ndef _own():\n    pass\n")
    assert public_names.collisions(tmp_path) == {"thing": ["kss747.b", "sigma2.a"]}
