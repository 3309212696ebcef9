"""docs/how-to-change.md#habits: no two public things with one name.
``tools/public_names.py`` lists the public ``def``/``class`` names that more than one module of
sigma2 and kss747 defines; this test fails on any (``ALLOWED``, now empty, is where a
reasoned exception would go; an allowed name that is gone fails too, so that it only
shrinks)."""
from __future__ import annotations

import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "tools"))
import public_names  # noqa: E402

ALLOWED: frozenset[str] = frozenset()
"""None left. Made one each since the rule came: Flight, Run, csv_text, written
(aircraft.model.Session, reference.ModelRun, sweep.table_csv, cli.common.note_written);
body_rates (kinematics; the cues' attitude-history form is private); Parameter, Row, Symbol,
compare, parse (the report's reader in kss747.transcription: Table2Parameter, ErrataRow,
PrintedSymbol, compare_part, read_appendix_b); Plan, Response, Result (omct_runs.OmctRun,
omct.FrequencyResponse, omct.OmctResult); Tables (timing_report.ReportTables); achieved
(cues.achieved_cues); address (variables.symbol_address); assemble_lines (the assembler's own:
assembler.run_passes); check (lead_lag.check_against_theory, scenario_params.checked_values);
clear, describe, encode, limit, format_text (cache_report.clear_cache / format_report,
aircraft.cache.describe_entry / encode_entry / size_limit); fails_cleanly (sigma2.cli's is
private); fit, gains (lead_lag.fit_gain_delay / sup_gains); flight (fig1.scaled_flight); fly
(aircraft.flown.flown_history; ``kss747.aircraft.fly`` stays its lazy alias); held
(sigma2.interrupts.uninterrupted); image_text (asm.linker.linked_image_text); parameters
(perception.vestibular_parameters, washout.filter_parameters); results (looky.result_words);
return_to_ground (findings.return_to_ground_attitudes); signed (variables.signed_words, beside
the scalar isa.signed); unpack (view.packing.unpack_series).

Then the module verbs and the rest: OutputSet, check_output (kss747.outputs.CommandOutputs,
check_writable); as_json, table, text, plot (audit.report.audit_json / audit_text,
compare_report.comparison_json / scenario_table / plot_comparison, omct_report.omct_json /
omct_table / omct_text / bode_plots, perception.perceived_table, notebook.summary_text);
run (omct.measure_responses, reference.run_as_programmed, washout.run_as_written,
fast.run_interpreted, translate.run_translated, kss747.__main__.start); execute (cpu's is
private); cache_directory (files.private_directory); link, names (kernels.link_library /
library_functions, catalog.scenario_names, cue_columns.column_names); main (kss747.cli.cli,
aircraft.variant.write_variant; ``sigma2.cli.main`` stays)."""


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
