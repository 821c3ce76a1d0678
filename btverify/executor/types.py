"""C++ types of ports and blackboard entries, and BT.CPP's conversions between values.

A type is named as BT.CPP demangles it ("int", "double", "std::string",
"BT::NodeStatus", ...); None is an entry or port that is not strongly typed
(`BT::AnyTypeAllowed`, or an entry first written with a string). Values are Python
`bool`, `int`, `float`, `str`, `Status`, `list` (a Loop queue) or `EMPTY`.

Follows include/behaviortree_cpp/basic_types.h and src/basic_types.cpp
(`convertFromString<T>`), include/behaviortree_cpp/utils/safe_any.hpp (`Any::cast`) and
src/blackboard.cpp (`isCastingSafe`).
"""

from __future__ import annotations

import re

from btverify.executor.status import Status
from btverify.script.values import EMPTY

INTEGER_TYPES = frozenset({
    "int", "long", "unsigned int", "unsigned long", "short", "unsigned short",
    "long long", "unsigned long long", "char", "unsigned char", "signed char",
    "int8_t", "int16_t", "int32_t", "int64_t", "uint8_t", "uint16_t", "uint32_t",
    "uint64_t", "unsigned", "size_t",
})
REAL_TYPES = frozenset({"double", "float"})
STRING_TYPE = "std::string"
UNTYPED = frozenset({None, "BT::AnyTypeAllowed", "BT::Any"})

_INTEGER_PREFIX = re.compile(r"\s*([+-]?\d+)")
_REAL_PREFIX = re.compile(r"\s*([+-]?(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)")
_QUEUE_ITEM = re.compile(r"std::shared_ptr<std::deque<([^,>]+(?:<[^>]*>)?)")


class ConversionError(ValueError):
    """A string or value that cannot become the wanted type; the text is BT.CPP's."""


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


def queue_item_type(cpp_type: str | None) -> str | None:
    """`std::shared_ptr<std::deque<int, ...>>` -> "int"; None for other types."""
    match = _QUEUE_ITEM.match(cpp_type or "")
    return match.group(1).strip() if match else None


def parse_integer(text: str) -> int | None:
    """An integer prefix, leading blanks allowed and trailing text ignored, as this
    BT.CPP build reads integers (SEMANTICS §3.10); None if there is none."""
    match = _INTEGER_PREFIX.match(text)
    return int(match.group(1)) if match else None


def parse_real(text: str) -> float | None:
    """A real-number prefix (leading blanks allowed, trailing text ignored), else None."""
    match = _REAL_PREFIX.match(text)
    return float(match.group(1)) if match else None


def from_string(text: str, cpp_type: str | None) -> object:
    """BT.CPP `convertFromString<T>` for the type named `cpp_type`."""
    if cpp_type in UNTYPED or cpp_type == STRING_TYPE:
        return text
    if cpp_type in INTEGER_TYPES:
        number = parse_integer(text)
        if number is None:
            raise ConversionError(f"Can't convert string [{text}] to integer")
        return number
    if cpp_type in REAL_TYPES:
        number = parse_real(text)
        if number is None:
            raise ConversionError(f"Can't convert string [{text}] to double")
        return number
    if cpp_type == "bool":
        return _bool_from_string(text)
    if cpp_type == "BT::NodeStatus":
        try:
            return Status.parse(text)
        except ValueError as error:
            raise ConversionError(str(error)) from None
    item_type = queue_item_type(cpp_type)
    if item_type is not None:
        return [from_string(item, item_type) for item in text.split(";") if item != ""]
    raise ConversionError(f"Can't convert string [{text}] to type [{cpp_type}]")


def _bool_from_string(text: str) -> bool:
    if text in ("true", "TRUE", "True", "1"):
        return True
    if text in ("false", "FALSE", "False", "0"):
        return False
    raise ConversionError("convertFromString(): invalid bool conversion")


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
