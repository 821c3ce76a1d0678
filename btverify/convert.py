"""How BehaviorTree.CPP 4.8.2 reads text as a value: the one conversion module of
btverify, used by the executor, the script evaluator and the compiler alike.

Two families of readers, as the engine (built as behaviortreepy ships it) uses them:

* `convertFromString<T>` (src/basic_types.cpp): what a port literal, a blackboard
  entry's converter (a string written into an `int` entry) and a Loop queue use.
  Integers are `std::from_chars`: no leading blank, no `+`, an optional `-`, the
  leading decimal digits, the rest ignored (`"3abc"` and `"3.0"` are 3, `"0x3"` 0,
  `"1e1"` and `"1_0"` 1; `" 3"`, `"+3"`, `""` fail); a 32-bit or narrower type is read
  as `int64` then bound-checked; unsigned 64-bit refuses `-`. Reals are `std::stod`.
  Booleans are exactly `0 1 true false True False TRUE FALSE`.
* the C library's `std::stoi` / `std::stol` / `std::stod` (leading blanks skipped, `+`
  accepted, the longest numeric prefix read, out of range an error, for `stod` also a
  result that underflows inexactly), which Switch's case matching
  (src/controls/switch_node.cpp) and a script's string-to-number (`Any::stringToNumber`)
  use in this build.

`ConversionError` carries BT.CPP's message.
"""

from __future__ import annotations

import math
import re
from fractions import Fraction

from btverify.status import Status

INT64 = (-(2**63), 2**63 - 1)
UINT64 = (0, 2**64 - 1)
BOUNDED_TYPES = {
    "int8_t": (-(2**7), 2**7 - 1), "signed char": (-(2**7), 2**7 - 1),
    "int16_t": (-(2**15), 2**15 - 1), "short": (-(2**15), 2**15 - 1),
    "int": (-(2**31), 2**31 - 1), "int32_t": (-(2**31), 2**31 - 1),
    "uint8_t": (0, 2**8 - 1), "unsigned char": (0, 2**8 - 1),
    "uint16_t": (0, 2**16 - 1), "unsigned short": (0, 2**16 - 1),
    "unsigned int": (0, 2**32 - 1), "unsigned": (0, 2**32 - 1),
    "uint32_t": (0, 2**32 - 1),
}
"""Types `convertFromString` reads as `int64` and then bound-checks."""
INT64_TYPES = frozenset({"long", "int64_t", "long long"})
UINT64_TYPES = frozenset({"unsigned long", "uint64_t", "unsigned long long", "size_t"})
NOT_FROM_STRING = {"char": (-(2**7), 2**7 - 1)}
"""Integer types without a `convertFromString` specialization (`char` is neither
`int8_t` nor `uint8_t`): BT.CPP's generic template throws for any text, yet `Any`
casts numbers to them (x86-64: `char` is signed)."""
INTEGER_BOUNDS = {**BOUNDED_TYPES, **dict.fromkeys(INT64_TYPES, INT64),
                  **dict.fromkeys(UINT64_TYPES, UINT64), **NOT_FROM_STRING}
"""Every C++ integer type name, as BT.CPP demangles it, with its range: the one table
of the executor, the compiler and lint."""
INTEGER_TYPES = frozenset(INTEGER_BOUNDS)
REAL_TYPES = frozenset({"double", "float"})
STRING_TYPE = "std::string"
UNTYPED = frozenset({None, "BT::AnyTypeAllowed", "BT::Any"})

_C_SPACE = " \t\n\v\f\r"
_FROM_CHARS_SIGNED = re.compile(r"-?[0-9]+")
_FROM_CHARS_UNSIGNED = re.compile(r"[0-9]+")
_STOL = re.compile(r"[+-]?[0-9]+")
_DECIMAL = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
_HEXADECIMAL = re.compile(r"([+-]?)0[xX]((?:[0-9a-fA-F]+\.?[0-9a-fA-F]*|\.[0-9a-fA-F]+))"
                          r"(?:[pP]([+-]?[0-9]+))?")
_SPECIAL = re.compile(r"[+-]?(?:inf(?:inity)?|nan(?:\([0-9A-Za-z_]*\))?)", re.IGNORECASE)
_QUEUE_ITEM = re.compile(r"std::shared_ptr<std::deque<([^,>]+(?:<[^>]*>)?)")
_SMALLEST_NORMAL = 2.2250738585072014e-308


class ConversionError(ValueError):
    """Text (or a value) that cannot become the wanted type; the message is BT.CPP's."""


# ---- the C++ library's readers ------------------------------------------------------

def from_chars_signed(text: str) -> int | None:
    """`std::from_chars` into `long`: the value, or None (no digits, or out of range)."""
    match = _FROM_CHARS_SIGNED.match(text)
    if match is None:
        return None
    number = int(match.group(0))
    return number if INT64[0] <= number <= INT64[1] else None


def from_chars_unsigned(text: str) -> int | None:
    """`std::from_chars` into `unsigned long` (no sign accepted)."""
    match = _FROM_CHARS_UNSIGNED.match(text)
    if match is None:
        return None
    number = int(match.group(0))
    return number if number <= UINT64[1] else None


def stol(text: str, bounds: tuple[int, int] = INT64) -> int | None:
    """`std::stol` (`std::stoi` with the 32-bit `bounds`): blanks skipped, a sign, the
    leading digits; None where it throws."""
    match = _STOL.match(text.lstrip(_C_SPACE))
    if match is None:
        return None
    number = int(match.group(0))
    return number if bounds[0] <= number <= bounds[1] else None


def stoi(text: str) -> int | None:
    return stol(text, BOUNDED_TYPES["int"])


def stod(text: str) -> float | None:
    """`std::stod` (glibc `strtod`, "C" locale): None where it throws, that is when no
    number starts the text (after blanks), on overflow, and on an inexact underflow."""
    body = text.lstrip(_C_SPACE)
    special = _SPECIAL.match(body)
    if special:
        return float(special.group(0).split("(")[0])
    hexadecimal = _HEXADECIMAL.match(body)
    if hexadecimal:
        exact = _hex_value(*hexadecimal.groups())
    else:
        decimal = _DECIMAL.match(body)
        if decimal is None:
            return None
        exact = Fraction(decimal.group(0))
    try:
        result = float(exact)
    except OverflowError:
        return None
    if math.isinf(result):
        return None
    if exact != 0 and abs(result) < _SMALLEST_NORMAL and Fraction(result) != exact:
        return None
    return -0.0 if result == 0 and body.startswith("-") else result


def _hex_value(sign: str, digits: str, exponent: str | None) -> Fraction:
    whole, _, fraction = digits.partition(".")
    mantissa = int((whole + fraction) or "0", 16)
    value = Fraction(mantissa) * Fraction(2) ** (int(exponent or 0) - 4 * len(fraction))
    return -value if sign == "-" else value


# ---- convertFromString<T> -----------------------------------------------------------

def integer_from_string(text: str, cpp_type: str = "int") -> int:
    """`convertFromString<T>` for an integer type `cpp_type`."""
    if cpp_type in NOT_FROM_STRING:
        raise ConversionError("You didn't implement the template specialization of "
                              f"convertFromString for this type: {cpp_type}")
    if cpp_type in UINT64_TYPES:
        number = from_chars_unsigned(text)
    else:
        number = from_chars_signed(text)
    if number is None:
        raise ConversionError(f"Can't convert string [{text}] to integer")
    low, high = INTEGER_BOUNDS[cpp_type]
    if not low <= number <= high:
        raise ConversionError(f"Value out of bound when converting [{text}] to integer")
    return number


def real_from_string(text: str) -> float:
    """`convertFromString<double>`: `std::stod`, whose exception says "stod"."""
    number = stod(text)
    if number is None:
        raise ConversionError("stod")
    return number


def bool_from_string(text: str) -> bool:
    """`convertFromString<bool>`."""
    if text in ("1", "true", "True", "TRUE"):
        return True
    if text in ("0", "false", "False", "FALSE"):
        return False
    raise ConversionError("convertFromString(): invalid bool conversion")


def status_from_string(text: str):
    """`convertFromString<NodeStatus>`: a `btverify.status.Status`."""
    try:
        return Status.parse(text)
    except ValueError:
        raise ConversionError(f"Cannot convert this to NodeStatus: {text}") from None


def queue_item_type(cpp_type: str | None) -> str | None:
    """`std::shared_ptr<std::deque<int, ...>>` -> "int"; None for other types."""
    match = _QUEUE_ITEM.match(cpp_type or "")
    return match.group(1).strip() if match else None


def split_string(text: str, delimiter: str = ";") -> list[str]:
    """BT.CPP `splitString`: every part, empty ones included, but no part after a
    trailing delimiter."""
    parts = text.split(delimiter)
    return parts[:-1] if parts and parts[-1] == "" else parts


def checked_at_creation(cpp_type: str | None) -> bool:
    """Whether `createNodeFromXML` tries to convert a literal of this port type (a port
    of type `BT::NodeStatus` is read only when ticked, as the engine shows)."""
    return (cpp_type == STRING_TYPE or cpp_type in INTEGER_TYPES or cpp_type in REAL_TYPES
            or cpp_type == "bool" or queue_item_type(cpp_type) is not None)


def from_string(text: str, cpp_type: str | None) -> object:
    """BT.CPP `convertFromString<T>` for the type named `cpp_type` (an untyped port or
    entry keeps the text)."""
    if cpp_type in UNTYPED or cpp_type == STRING_TYPE:
        return text
    if cpp_type in INTEGER_TYPES:
        return integer_from_string(text, cpp_type)
    if cpp_type in REAL_TYPES:
        return real_from_string(text)
    if cpp_type == "bool":
        return bool_from_string(text)
    if cpp_type == "BT::NodeStatus":
        return status_from_string(text)
    item_type = queue_item_type(cpp_type)
    if item_type is not None:
        return [from_string(item, item_type) for item in split_string(text)]
    raise ConversionError(f"Can't convert string [{text}] to type [{cpp_type}]")


# ---- Switch ------------------------------------------------------------------------

FLT_EPSILON = 1.1920928955078125e-07


def cases_match(variable: str, case: str, enums=None) -> bool:
    """BT.CPP `details::CheckStringEquality` as this build has it: equal strings; else
    both read by `std::stoi` (or as registered enum names) and equal; else both read by
    `std::stod` and within FLT_EPSILON (so NaN and infinities never match)."""
    if variable == case:
        return True

    def as_int(text: str) -> int | None:
        if enums is not None and enums(text) is not None:
            return enums(text)
        return stoi(text)

    left, right = as_int(variable), as_int(case)
    if left is not None and right is not None and left == right:
        return True
    left_real, right_real = stod(variable), stod(case)
    return (left_real is not None and right_real is not None
            and abs(left_real - right_real) <= FLT_EPSILON)
