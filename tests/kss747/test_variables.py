"""kss747.variables: the variable map, SI <-> word conversion, input ranges
(docs/kss-system.md#input-ranges)."""
from __future__ import annotations

import numpy as np
import pytest

from kss747 import variables as V
from kss747.scenarios import DISCRETES, INPUT_SYMBOLS


def test_every_input_symbol_of_the_scenario_interface_has_an_entry():
    for symbol in INPUT_SYMBOLS:
        assert V.variable(symbol).role in ("input", "state")
    assert set(V.DISCRETE_WORDS) == set(DISCRETES)


@pytest.mark.parametrize("symbol, scale", [
    # docs/kss-system.md#variable-table = Appendix A scale factors
    ("MFXWB", 1.748), ("MFYWB", 2.0), ("MFZWB", 6.0), ("VPR", 1.0), ("VHR", 1.0), ("VRR", 2.0),
    ("VPRD", 2.0), ("VHRD", 2.0), ("VRRD", 4.0), ("UWD", 10.0), ("VWD", 8.0), ("WWD", 40.0),
    ("MXC", 11.3952), ("MZC", 49.854), ("MROLLC", 1.0), ("BXDD", 10.0), ("BXDM", 10.0),
    ("BXM", 11.3952), ("MROLLDD", 4.0), ("MROLLDM", 2.0), ("MROLLM", 2.0),
])
def test_scales_are_appendix_a(symbol, scale):
    assert V.variable(symbol).scale == scale


def test_half_scale_roll_cue_is_recorded_as_programmed():
    """Half-scale roll cue (docs/kss-system.md#half-scale-roll): SROLLDD = BROLLDD + MROLLDD adds a
    scale-4 word to a scale-2 word and is used at scale 2 (KR20 = 0.044 * 2, Appendix A); likewise
    SROLLDM at scale 1."""
    assert V.variable("SROLLDD").scale == V.variable("BROLLDD").scale == 2.0
    assert V.variable("MROLLDD").scale == 4.0
    assert V.variable("SROLLDM").scale == V.variable("BROLLDM").scale == 1.0
    assert "half" in V.variable("SROLLDD").note and "half" in V.variable("SROLLDM").note


def test_word_si_round_trip_and_plus_one_is_7fff():
    """value = word / 32768 * S; +S is stored as 7FFF (CPITCHSM DATA X'7FFF', Part 2 l. 201)."""
    words, sat = V.to_words("VCSAB", [1.0, -1.0, 0.5, 0.0])
    assert words.tolist() == [0x7FFF, 0x8000, 0x4000, 0]
    assert not sat.any()
    x = np.linspace(-1.9, 1.9, 101)
    w, _ = V.to_words("VRR", x)
    assert np.max(np.abs(V.to_si("VRR", w) - x)) <= V.variable("VRR").lsb / 2


def test_low_half_is_unsigned():
    """The L/S part of a double-precision integrator is the unsigned low word (Part 1 l. 186:
    ADD of the low product half, then RADDC E,A carries into the M/S part)."""
    assert V.to_si("BXL", [0xFFFF])[0] == pytest.approx(65535 / 2**31 * 11.3952)
    assert V.to_si("TIMER", [0xFFEC])[0] == -20


def test_out_of_range_input_is_reported_never_wrapped():
    """Input ranges, refused not wrapped (docs/kss-system.md#input-ranges): an input that does not
    fit its word is refused, naming the symbol, the first frame, the value and the range."""
    with pytest.raises(V.InputRangeError) as err:
        V.to_words("VRR", [0.0, 1.0, 2.5, 3.0])
    e = err.value
    assert (e.symbol, e.frame, e.value, e.low, e.high) == ("VRR", 2, 2.5, -2.0, 2.0)
    assert "VRR" in str(e) and "frame 2" in str(e) and "2.5" in str(e)
    with pytest.raises(V.InputRangeError, match="finite"):
        V.to_words("VRR", [0.0, float("nan")], saturate=True)


def test_saturate_clips_and_marks_the_frames():
    words, sat = V.to_words("VRR", [0.0, 2.5, -3.0, 1.0], saturate=True)
    assert sat.tolist() == [False, True, True, False]
    assert words.tolist()[1:3] == [0x7FFF, 0x8000]


def test_a_tighter_limit_is_checked_the_same_way():
    with pytest.raises(V.InputRangeError, match="LOOP1"):
        V.to_words("MFXWB", [0.5, 1.1], limit=(-1.02, 1.02, "LOOP1 wraps"))
    words, sat = V.to_words("MFXWB", [0.5, 1.1], saturate=True, limit=(-1.02, 1.02, "x"))
    assert sat.tolist() == [False, True]
    assert V.to_si("MFXWB", words)[1] == pytest.approx(1.02, abs=V.variable("MFXWB").lsb)


@pytest.mark.parametrize("name, on, off", [
    ("on_ground", 0xFFFF, 0), ("ground_speed_zero", 0, 1), ("freeze", 0x0880, 0),
    ("return_to_ground", 0, 0x0008)])
def test_discrete_words(name, on, off):
    """VBOG < 0 on ground (Part 1 l. 51-52); VVXBP = 0 zero speed (l. 55-56); ACTFLG04 & 0880
    freeze (l. 27-29, 347); DISOP075 bit 12 = 0 return to ground (Part 2 l. 144-146)."""
    _, words = V.discrete_words(name, [True, False])
    assert words.tolist() == [on, off]
    if name == "on_ground":
        assert V.signed(words)[0] < 0


def test_unknown_symbol_is_a_typed_error():
    with pytest.raises(V.UnknownVariableError, match="NOPE"):
        V.variable("NOPE")
    with pytest.raises(V.UnknownVariableError, match="not in the linked image"):
        V.address("MXC", {})


def test_every_variable_is_a_word_of_the_linked_image():
    """Addresses come from the link, never typed: every entry resolves, no two share a word,
    and the symbols named in the table of docs/kss-system.md#variable-table sit where the listings
    prove them."""
    from kss747.harness import build_image
    symbols = build_image().symbols
    addresses = [V.address(s, symbols) for s in V.VARIABLES]
    assert len(set(addresses)) == len(addresses)
    for symbol, at in (("MFXWB", 0x10A8), ("VCSAB", 0x0851), ("VBOG", 0x08B3), ("MXC", 0x10C3),
                       ("MROLLC", 0x10C8), ("ACTFLG04", 0x0FE0), ("DISOP075", 0x01B9)):
        assert V.address(symbol, symbols) == at
    assert V.address("MZ", symbols) == symbols["MOTION"] - 4


def test_discrete_masks_are_the_listing_constants():
    """ACTFLG04's mask is BIT4&8 (both programs' DATA X'0880'), DISOP075's bit is BIT12."""
    from kss747.harness import build_image
    image = build_image()
    for module in ("MAINMN1", "MAINMN2"):
        assert image.memory[image.symbols[f"{module}.BIT4&8"]] == V.FREEZE_MASK
    assert image.memory[image.symbols["BIT12"]] == V.RETURN_TO_GROUND_BIT


def test_program_limits_follow_from_the_assembled_kscale_constants():
    """docs/kss-system.md#input-ranges: LOOP1's MUL KSCALE,1 / SALD 3 wraps beyond |F_x/W| ~ 1.02 g,
    |F_y/W| ~ 0.815 g, |F_z/W| ~ 4.08 g; derived from the image, and each bound is the last
    word whose product * 8 still fits 32 bits."""
    from kss747.harness import build_image
    image = build_image()
    limits = V.program_limits(image.memory, image.symbols)
    for symbol, constant, approx in (("MFXWB", "KXU1", 1.02), ("MFYWB", "KYV1", 0.815),
                                     ("MFZWB", "KZW1", 4.08)):
        low, high, why = limits[symbol]
        assert high == pytest.approx(approx, abs=0.01) and low == pytest.approx(-high, rel=1e-3)
        k = int(image.memory[image.symbols[constant]])
        top = int(round(high / V.variable(symbol).lsb))
        assert top * k * 8 < 2**31 <= (top + 1) * k * 8
        assert constant in why
