"""Whether a port's literal value converts to the port's declared C++ type.

Follows BT.CPP `convertFromString` (src/basic_types.cpp): in v4 integers must be whole
(`std::from_chars`, bound-checked as `btverify.convert.INTEGER_BOUNDS` says, `0x` hex
accepted; `char` has no converter at all), in v3 `std::stoi` reads a leading
number and ignores the rest; doubles go through `std::stod`, which reads the longest
numeric prefix; bools are `0 1 true false TRUE FALSE True False`; a NodeStatus is spelt
as BT.CPP prints it. A `{key}` value is a blackboard reference, not a literal
(`btverify.pointer.skips_creation_check`, as `createNodeFromXML` tells them); an empty
value (Groot 1 writes one for every port left blank) is not checked.
Types lint does not know (strings, `BT::Any`, user types) accept anything.
"""

from __future__ import annotations

import re

from btverify.convert import INTEGER_BOUNDS, NOT_FROM_STRING
from btverify.pointer import skips_creation_check

_FLOATS = {"double", "float"}
_BOOLS = {"bool"}
_STATUSES = {"BT::NodeStatus", "NodeStatus"}
_BOOL_SPELLINGS = {"0", "1", "true", "false", "TRUE", "FALSE", "True", "False"}
_STATUS_NAMES = {3: ("IDLE", "RUNNING", "SUCCESS", "FAILURE"),
                 4: ("IDLE", "RUNNING", "SUCCESS", "FAILURE", "SKIPPED")}
_WHOLE_INTEGER = re.compile(r"[+-]?(0[xX][0-9a-fA-F]+|[0-9]+)")
_LEADING_INTEGER = re.compile(r"\s*[+-]?[0-9]+")
_LEADING_DOUBLE = re.compile(
    r"\s*[+-]?(([0-9]+\.?[0-9]*|\.[0-9]+)([eE][+-]?[0-9]+)?|inf(inity)?|nan)", re.IGNORECASE)


def conversion_error(value: str, type_name: str | None, version: int) -> str | None:
    """Why BT.CPP `version` cannot convert literal `value` to `type_name`, else None."""
    if type_name is None or value == "" or skips_creation_check(value):
        return None
    name = type_name.strip()
    if name in NOT_FROM_STRING:
        return f"BehaviorTree.CPP has no convertFromString<{name}>: no text converts to it"
    if name in INTEGER_BOUNDS:
        return _integer_error(value, name, version)
    if name in _FLOATS:
        if not _LEADING_DOUBLE.match(value):
            return f"'{value}' is not a number"
        return None
    if name in _BOOLS:
        if value not in _BOOL_SPELLINGS:
            return f"'{value}' is not a bool (use true or false)"
        return None
    if name in _STATUSES:
        names = _STATUS_NAMES[version]
        if value not in names:
            return f"'{value}' is not a NodeStatus (one of {', '.join(names)})"
        return None
    return None


def _integer_error(value: str, type_name: str, version: int) -> str | None:
    low, high = INTEGER_BOUNDS[type_name]
    if version == 3:
        match = _LEADING_INTEGER.match(value)
        if match is None:
            return f"'{value}' is not an integer"
        number = int(match.group())
    else:
        if _WHOLE_INTEGER.fullmatch(value) is None:
            return f"'{value}' is not an integer"
        number = int(value, 0) if "x" in value.lower() else int(value)
    if not low <= number <= high:
        return f"{number} is out of range for {type_name} ({low}..{high})"
    return None
