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
OutputSet as_json cache_directory check_output execute link main names plot run table text
""".split())
"""The names left, and why each stays:

- ``OutputSet``, ``check_output``: ``kss747.outputs`` is ``sigma2.outputs``' API under the same
  names, raising kss747's ``OutputError`` (a caller switches packages, not names).
- ``as_json``, ``plot``, ``table``, ``text``: a report module's verbs, called through the module
  (``compare_report.table``, ``omct_report.text``, ``perception.table``, ``fig1.plot``);
  ``sigma2.checks.text`` is one of the argument-check family (``checks.real``, ``checks.path``).
- ``run``: a model's or engine's verb (``omct.run``, ``washout.run``, ``reference.run``,
  ``kss747.__main__.run``; ``sigma2.fast.run`` and ``sigma2.translate.run``: the engines).
- ``execute``: ``cpu.execute`` and ``semantics.execute``, the engines' own (not renamed here: the
  engine files are another change's).
- ``cache_directory``: ``translate.cache_directory()`` (the translation cache's path) and
  ``files.cache_directory(path)`` (make one private), which the translator calls.
- ``link``: ``asm.linker.link`` (object modules -> image) and ``kernels.link`` (the kernel
  library into the translator's LLVM module), each called through its module.
- ``main``: ``kss747.cli.main`` and ``sigma2.cli.main`` (the console scripts, kept as they are)
  and ``aircraft.variant.main`` (``tools/aircraft_variant.py``).
- ``names``: ``catalog.names()`` (the scenario names, docs/scenarios.md),
  ``cue_columns.names(options)`` (its caller is ``kss747.sweep.table``) and ``kernels.names()``.

Made one each since the rule came: Flight, Run, csv_text, written (aircraft.model.Session,
reference.ModelRun, sweep.table_csv, cli.common.note_written); body_rates (kinematics; the
cues' attitude-history form is private); Parameter, Row, Symbol, compare, parse (the report's
reader in kss747.transcription: Table2Parameter, ErrataRow, PrintedSymbol, compare_part,
read_appendix_b); Plan, Response, Result (omct_runs.OmctRun, omct.FrequencyResponse,
omct.OmctResult); Tables (timing_report.ReportTables); achieved (cues.achieved_cues); address
(variables.symbol_address); assemble_lines (the assembler's own: assembler.run_passes); check
(lead_lag.check_against_theory, scenario_params.checked_values); clear, describe, encode, limit,
format_text (cache_report.clear_cache / format_report, aircraft.cache.describe_entry /
encode_entry / size_limit); fails_cleanly (sigma2.cli's is private); fit, gains
(lead_lag.fit_gain_delay / sup_gains); flight (fig1.scaled_flight); fly
(aircraft.flown.flown_history; ``kss747.aircraft.fly`` stays its lazy alias); held
(sigma2.interrupts.uninterrupted); image_text (asm.linker.linked_image_text); parameters
(perception.vestibular_parameters, washout.filter_parameters); results (looky.result_words);
return_to_ground (findings.return_to_ground_attitudes); signed (variables.signed_words, beside
the scalar isa.signed); unpack (view.packing.unpack_series)."""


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
