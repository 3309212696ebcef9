"""No hang on big inputs (docs/reliability.md#no-hangs): work that grew with the square of the input
now grows with the input. Checked by counting, not by timing (timings are tools/bench/)."""
from sigma2.asm import assemble_lines
from sigma2.asm.assembly import Assembly
from sigma2.asm.listing import listing_text


def test_the_symbol_table_of_many_externals_reads_the_words_once(monkeypatch):
    """An external prints its last ADRL word's location (docs/assembler.md#outputs); it was found by
    a scan of every word per external: 8,000 REFs took 27 s to list."""
    n = 500
    lines = [f" REF E{i}" for i in range(n)] + [" CSECT"] + [f" ADRL E{i}" for i in range(n)]
    a = assemble_lines(lines + [" ADRL E0", " END"], "refs.asm")
    scans = []
    words = Assembly.words.fget
    monkeypatch.setattr(Assembly, "words", property(lambda self: scans.append(1) or words(self)))
    table = a.symbol_table()
    assert table["E0"] == (n, "E") and table[f"E{n - 1}"] == (n - 1, "E")
    listing_text(a)
    assert len(scans) <= 2
