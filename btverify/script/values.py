"""Script values and BT.CPP's conversions between them (`BT::Any`, BT.CPP 4.8.2).

A value is a Python `int` (BT.CPP holds every integer as `int64_t`), `float` (`double`),
`str`, or `EMPTY`: an entry that exists without a value, or the empty `Any` some
operations produce (`1 .. 2`). A `bool` coming from outside counts as the integer 0/1,
as it does in BT.CPP.

The conversions follow `include/behaviortree_cpp/utils/safe_any.hpp` and
`convert_impl.hpp` and raise `ScriptRuntimeError(..., in_script=False)` with the text
that BT.CPP 4.8.2's `std::runtime_error` carries (observed through behaviortreepy).
"""

from __future__ import annotations

import math
from typing import Union

from btverify.convert import stod, stol
from btverify.script.errors import ScriptRuntimeError

INT64_MIN = -(2**63)
INT64_MAX = 2**63 - 1


class _Empty:
    """The type of `EMPTY`."""

    _instance: _Empty | None = None

    def __new__(cls) -> _Empty:
        if cls._instance is None:
            cls._instance = super().__new__(cls)
        return cls._instance

    def __repr__(self) -> str:
        return "EMPTY"

    def __bool__(self) -> bool:
        return False


EMPTY = _Empty()
"""No value (an empty `BT::Any`)."""

Value = Union[int, float, str]
"""A non-empty script value."""

MaybeValue = Union[int, float, str, _Empty]


def is_number(value: object) -> bool:
    return isinstance(value, (int, float))


def is_string(value: object) -> bool:
    return isinstance(value, str)


def cpp_type_of(value: MaybeValue) -> str:
    """The demangled C++ type BT.CPP gives a value that a script computed."""
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, int):
        return "long"
    if isinstance(value, float):
        return "double"
    if isinstance(value, str):
        return "std::string"
    return "std::nullptr_t"


def _fail(message: str) -> ScriptRuntimeError:
    return ScriptRuntimeError(message, in_script=False)


def require_value(value: MaybeValue) -> Value:
    """`value`, or BT.CPP's error for casting an empty `Any`."""
    if value is EMPTY:
        raise _fail("Any::cast failed because it is empty")
    return value  # type: ignore[return-value]


def to_double(value: MaybeValue) -> float:
    """`Any::cast<double>()`: integers must be exactly representable; strings are parsed."""
    value = require_value(value)
    if isinstance(value, float):
        return value
    if isinstance(value, int):
        as_float = float(value)
        if int(as_float) != value:
            raise _fail("Loss of precision when converting a large integer number "
                        f"to floating point:{int(value)}")
        return as_float
    return string_to_double(value)


def to_int64(value: MaybeValue) -> int:
    """`Any::cast<int64_t>()`: a double must be integral and in range."""
    value = require_value(value)
    if isinstance(value, int):
        return int(value)
    if isinstance(value, float):
        if (math.isnan(value) or value > float(INT64_MAX) or value < float(INT64_MIN)
                or value != math.floor(value)):
            raise _fail("Invalid floating point to integer conversion")
        return int(value)
    return string_to_int64(value)


def to_bool(value: MaybeValue) -> bool:
    """`Any::cast<bool>()` (what ScriptCondition and the pre-conditions apply).

    A negative number is refused; an integer must be 0 or 1; a non-negative double is
    true when non-zero; a string is refused.
    """
    value = require_value(value)
    if is_number(value) and value < 0:
        raise _fail("Value is negative and can't be converted to unsigned")
    if isinstance(value, int):
        if value not in (0, 1):
            raise _fail("Implicit casting to bool is not allowed")
        return bool(value)
    if isinstance(value, float):
        return value != 0.0
    raise _fail("[Any::convert]: no known safe conversion between [std::string] and [bool]")


def to_string(value: MaybeValue) -> str:
    """`Any::cast<std::string>()`: integers in decimal, doubles as `std::to_string` (%f)."""
    value = require_value(value)
    if isinstance(value, str):
        return value
    if isinstance(value, int):
        return str(int(value))
    if math.isnan(value):
        return "-nan" if math.copysign(1.0, value) < 0 else "nan"
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return "%f" % value


def string_to_double(text: str) -> float:
    """`Any::stringToNumber<double>` in this build: `std::stod` (`btverify.convert`)."""
    number = stod(text)
    if number is None:
        raise _fail("Any failed string to number conversion")
    return number


def string_to_int64(text: str) -> int:
    """`Any::stringToNumber<int64_t>` in this build: `std::stol`."""
    number = stol(text)
    if number is None:
        raise _fail("Any failed string to number conversion")
    return number
