"""EQU with forward references (docs/assembler.md#directives: forward chains allowed;
docs/assembler.md#equ): settled in topological order, each EQU once; a cycle is a located error
naming the chain."""
from hypothesis import given, settings
from hypothesis import strategies as st

from sigma2.asm import assemble_lines


def errors(*lines):
    a = assemble_lines([*lines, "         END"], "equ.asm")
    return a, [(e.line, e.column, e.message) for e in a.errors]


def test_a_long_forward_chain_is_settled_each_equ_once(monkeypatch):
    """Linear time, checked by counting work instead of timing it: a chain of N forward EQUs
    takes N + 1 evaluations in pass 1 and after (the round-by-round settling took ~N^2 / 2)."""
    from sigma2.asm.passes import PassState
    calls = []
    original = PassState.expression
    monkeypatch.setattr(PassState, "expression",
                        lambda self, f: calls.append(1) or original(self, f))
    n = 2000
    source = [f"S{i} EQU S{i + 1}+1" for i in range(n)] + [f"S{n} EQU 1", " END"]
    a = assemble_lines(source, "chain.asm")
    assert a.errors == [] and a.symbol_table()["S0"] == (n + 1, "A")
    assert len(calls) <= 2 * n + 10            # pass 1 once each, the settling once each


def test_the_order_of_definitions_does_not_matter():
    _, found = errors("A EQU B+C", "B EQU C*2", "C EQU D-1", "D EQU 4", " DATA A")
    assert found == []
    a, _ = errors("A EQU B+C", "B EQU C*2", "C EQU D-1", "D EQU 4", " DATA A")
    assert a.statements[4].words[0].word == 9


def test_a_cycle_is_one_located_error_per_equ_naming_the_chain():
    _, found = errors("A EQU B", "B EQU C+1", "C EQU A", "D EQU 1")
    assert found == [(1, 7, "EQU cycle: A -> B -> C -> A"), (2, 7, "EQU cycle: A -> B -> C -> A"),
                     (3, 7, "EQU cycle: A -> B -> C -> A")]


def test_a_self_reference_and_a_user_of_a_cycle():
    _, found = errors("S EQU S+1", "U EQU S")
    assert found[0] == (1, 7, "EQU cycle: S -> S") and found[1][:2] == (2, 7)
    assert "S" in found[1][2]


def test_a_long_cycle_message_is_shortened():
    lines = [f"S{i} EQU S{(i + 1) % 50}" for i in range(50)]
    _, found = errors(*lines)
    assert len(found) == 50
    assert found[0][2] == "EQU cycle: S0 -> S1 -> S2 -> S3 -> S4 -> S5 -> S6 -> ... (50 EQUs) -> S0"


def test_dollar_in_a_deferred_equ_is_the_location_of_its_own_line():
    """$ is the location counter of the EQU's line (docs/isa.md#location-counter), even when the EQU
    is settled after pass 1 because of its forward reference (it used to take the end of the
    section)."""
    a, found = errors(" DATA 1", "E EQU $+F", " DATA 2,3", "F EQU 2", " DATA E")
    assert found == [] and a.symbol_table()["E"] == (3, "R")


def test_an_undefined_symbol_in_a_chain_is_reported_once_where_it_is_used():
    _, found = errors("A EQU B", "B EQU NOWHERE")
    assert (2, 7, "undefined symbol NOWHERE") in found


def reference_values(equs: list[tuple[int, int | None]]) -> dict[int, int | None]:
    """What each EQU ``S<i> EQU S<j>+1`` (or ``EQU 7`` for j None) is worth, by plain
    recursion; None on a cycle or behind one."""
    values: dict[int, int | None] = {}

    def value(i, seen):
        if i in values:
            return values[i]
        j = equs[i][1]
        result = 7 if j is None else None if j in seen else value(j, seen | {i})
        result = None if result is None else result + (0 if j is None else 1)
        values.setdefault(i, result)
        return values[i]
    for i in range(len(equs)):
        value(i, frozenset())
    return values


@settings(max_examples=300, deadline=None)
@given(st.integers(1, 12).flatmap(lambda n: st.lists(
    st.tuples(st.just(0), st.none() | st.integers(0, n - 1)), min_size=n, max_size=n)))
def test_any_equ_graph_settles_like_plain_recursion(equs):
    """Random EQU graphs in random order: every EQU gets the recursive value, or (on or behind a
    cycle) a located error; nothing else is raised."""
    lines = [f"S{i} EQU {'7' if j is None else f'S{j}+1'}" for i, (_, j) in enumerate(equs)]
    a = assemble_lines(lines + [" END"], "graph.asm")
    expected = reference_values(equs)
    table = a.symbol_table()
    failed = {e.line - 1 for e in a.errors}
    for i in range(len(equs)):
        if expected[i] is None:
            assert i in failed and f"S{i}" not in table
        else:
            assert i not in failed and table[f"S{i}"] == (expected[i], "A")
