"""The sweep's cue columns (kss747.cue_columns, the spec's [cues] table,
docs/sweeps.md#the-table)."""
from __future__ import annotations

import pytest

from kss747 import cue_columns, sweep


def _spec(tmp_path, cues: str):
    path = tmp_path / "s.toml"
    path.write_text('seconds = 10\nscenarios = ["aileron-step"]\n' + cues
                    + '[[variants]]\nname = "KX1"\nconstants = { KX1 = [-0.015, -0.06] }\n')
    return str(path)


def test_cue_columns_follow_a_patched_constant(tmp_path):
    """KX1, the x specific-force error gain, changes OMCT test 7 (pitch -> surge) at 1 rad/s
    and not test 1 (the pitch rate, which it does not enter: the achieved rate moves by
    MOTOUT's rounding alone, 1e-4 of it); the perceived columns are there for every run."""
    spec = sweep.load_spec(_spec(tmp_path, '[cues]\nperceived = true\n'
                                            'omct = { tests = [1, 7], frequencies = [1.0] }\n'))
    rows = [sweep.fly_run(r) for r in spec.runs]
    assert all(r["status"] == "ok" for r in rows), rows
    table = sweep.make_table(spec, dict(enumerate(rows)))
    for name in cue_columns.column_names(spec.cues):
        assert name in table.columns
    g1, g7 = table.column("omct1_gain_1"), table.column("omct7_gain_1")
    assert g1[0] == pytest.approx(g1[1], rel=1e-3)
    assert abs(g7[0] - g7[1]) > 0.1
    assert table.kind("false_cues") == "int" and table.column("false_cues")[0] >= 1


@pytest.mark.parametrize("cues, key", [
    ("[cues]\nperceived = 'nope'\n", "cues.perceived"),
    ("[cues]\nomct = { tests = [11], frequencies = [1.0] }\n", "cues.omct.tests[0]"),
    ("[cues]\nomct = { tests = [1], frequencies = [100.0] }\n", "cues.omct.frequencies[0]"),
    ("[cues]\nomct = { tests = [1] }\n", "cues.omct"),
    ("[cues]\nwhat = 1\n", "cues.what"),
])
def test_bad_cues_tables_are_located(tmp_path, cues, key):
    with pytest.raises(sweep.SpecError, match=f": {key.replace('[', '.').replace(']', '.')}"):
        sweep.load_spec(_spec(tmp_path, cues))
