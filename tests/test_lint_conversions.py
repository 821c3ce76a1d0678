"""Lint's check of a port literal and the executor's `convertFromString` agree: on which
texts convert to each integer, real and bool type (the syntax of `std::from_chars` and
`std::stod`, the range of every C++ integer type name), and on `char`, which BT.CPP
4.8.2 cannot convert from text at all (no `convertFromString<char>` in
src/basic_types.cpp)."""

import pytest
from hypothesis import given, strategies as st

from btverify.convert import INTEGER_BOUNDS, NOT_FROM_STRING, ConversionError, from_string
from btverify.lint.values import conversion_error


def _converts(text: str, cpp_type: str) -> bool:
    try:
        from_string(text, cpp_type)
    except ConversionError:
        return False
    return True


@pytest.mark.parametrize("cpp_type", sorted(INTEGER_BOUNDS))
def test_lint_and_the_executor_accept_the_same_integers(cpp_type):
    low, high = INTEGER_BOUNDS[cpp_type]
    for number in (low - 1, low, 0, 1, high, high + 1):
        text = str(number)
        assert (conversion_error(text, cpp_type, 4) is None) == _converts(text, cpp_type), \
            (cpp_type, text)


def test_a_literal_for_a_char_port_is_refused_by_both():
    assert "char" in NOT_FROM_STRING
    assert not _converts("65", "char") and not _converts("A", "char")
    assert "convertFromString<char>" in conversion_error("65", "char", 4)


def test_the_signed_and_unsigned_bytes_keep_their_ranges():
    assert INTEGER_BOUNDS["int8_t"] == INTEGER_BOUNDS["signed char"] == (-128, 127)
    assert INTEGER_BOUNDS["uint8_t"] == INTEGER_BOUNDS["unsigned char"] == (0, 255)
    assert INTEGER_BOUNDS["long"] == (-(2**63), 2**63 - 1)


SPELLINGS = ["3", "-3", "+3", " 3", "3 ", "3abc", "3.0", "1e1", "0x1A", "-0", "-", "abc",
             "1_0", ".5", "5.", "-.5e-3", "inf", "-infinity", "nan", "0X", "true", "False",
             "TRUE", "yes", "1", "0", "00", "9" * 25]
TYPES = sorted(INTEGER_BOUNDS.keys() - NOT_FROM_STRING.keys()) + ["double", "float", "bool"]


@pytest.mark.parametrize("cpp_type", TYPES)
def test_lint_and_the_executor_read_the_same_spellings(cpp_type):
    for text in SPELLINGS:
        assert (conversion_error(text, cpp_type, 4) is None) == _converts(text, cpp_type), \
            (cpp_type, text)


@given(text=st.text(alphabet="0123456789+-. exXaAfFinINtrueTRUEls_", min_size=1, max_size=8),
       cpp_type=st.sampled_from(TYPES))
def test_lint_and_the_executor_agree_on_any_text(text, cpp_type):
    assert (conversion_error(text, cpp_type, 4) is None) == _converts(text, cpp_type)
