"""C++ types of ports and blackboard entries, and BT.CPP's conversions between values.

A type is named as BT.CPP demangles it ("int", "double", "std::string",
"BT::NodeStatus", ...); None is an entry or port that is not strongly typed
(`BT::AnyTypeAllowed`, or an entry first written with a string). Values are Python
`bool`, `int`, `float`, `str`, `Status`, `list` (a Loop queue) or `EMPTY`.

Reading text (`convertFromString<T>`) is `btverify.convert`; this module adds
include/behaviortree_cpp/utils/safe_any.hpp (`Any::cast`) and src/blackboard.cpp
(`isCastingSafe`).
"""

from __future__ import annotations

from btverify.convert import (
    INTEGER_TYPES, REAL_TYPES, STRING_TYPE, UNTYPED, ConversionError, from_string,
    queue_item_type,
)
from btverify.executor.status import Status
from btverify.script.values import EMPTY

ANY_TYPE = "BT::Any"

__all__ = ["ANY_TYPE", "ConversionError", "INTEGER_TYPES", "REAL_TYPES", "STRING_TYPE", "UNTYPED",
           "cast", "casting_is_safe", "from_string", "is_strongly_typed", "parse_string",
           "queue_item_type",
           "value_type"]


def value_type(value: object) -> str | None:
    """The C++ type BT.CPP gives `value` as the binding writes it (`set_int` is int)."""
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, int):
        return "int"
    if isinstance(value, float):
        return "double"
    if isinstance(value, str):
        return STRING_TYPE
    if isinstance(value, Status):
        return "BT::NodeStatus"
    return None


def is_strongly_typed(cpp_type: str | None) -> bool:
    return cpp_type not in UNTYPED


def parse_string(cpp_type: str | None, text: str) -> tuple[object, str | None]:
    """BT.CPP `TypeInfo::parseString` of an entry's type: (value, its type). An entry
    without a converter (`AnyTypeAllowed`) gives `EMPTY`; a `BT::Any` entry's converter
    throws; a string entry keeps the text."""
    if cpp_type is None or cpp_type == "BT::AnyTypeAllowed":
        return EMPTY, None
    if cpp_type == ANY_TYPE:
        raise ConversionError("You didn't implement the template specialization of "
                              "convertFromString for this type: BT::Any")
    return from_string(text, cpp_type), cpp_type


def cast(value: object, cpp_type: str | None) -> object:
    """BT.CPP `Any::cast<T>()` of a stored value to the type a port wants."""
    if value is EMPTY:
        raise ConversionError("Any::cast failed because it is empty")
    if cpp_type in UNTYPED:
        return value
    if isinstance(value, str):
        return from_string(value, cpp_type)
    if cpp_type == STRING_TYPE:
        if isinstance(value, bool):
            return "1" if value else "0"
        if isinstance(value, (int, float)):
            return str(value) if isinstance(value, int) else "%f" % value
        raise ConversionError(f"Any::cast failed: no conversion to [{cpp_type}]")
    if cpp_type in INTEGER_TYPES or cpp_type == "bool":
        if isinstance(value, (bool, int)) or (isinstance(value, float) and value.is_integer()):
            number = int(value)
            if cpp_type == "bool":
                if number not in (0, 1):
                    raise ConversionError("Implicit casting to bool is not allowed")
                return bool(number)
            if cpp_type.startswith("unsigned") or cpp_type.startswith("uint"):
                if number < 0:
                    raise ConversionError("Value outside the max numerical limit.")
            return number
        raise ConversionError("Invalid floating point to integer conversion")
    if cpp_type in REAL_TYPES:
        if isinstance(value, (bool, int, float)):
            return float(value)
    if cpp_type == "BT::NodeStatus" and isinstance(value, Status):
        return value
    if queue_item_type(cpp_type) is not None and isinstance(value, list):
        return value
    raise ConversionError(f"Any::cast failed: no conversion to [{cpp_type}]")


def casting_is_safe(cpp_type: str | None, value: object) -> bool:
    """BT.CPP `isCastingSafe`: a number written to an entry of another numeric type."""
    if not isinstance(value, (bool, int, float)):
        return False
    if cpp_type in REAL_TYPES:
        return True
    if cpp_type in INTEGER_TYPES or cpp_type == "bool":
        try:
            cast(value, cpp_type)
        except ConversionError:
            return False
        return True
    return False
