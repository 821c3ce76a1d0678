"""Whether a port's literal value converts to the port's declared C++ type.

In v4 the answer is the executor's own (`btverify.convert.from_string`, BT.CPP 4.8.2's
`convertFromString`: integers by `std::from_chars`, which reads an optional `-` and the
leading digits and ignores the rest, bound-checked; reals by `std::stod`; bools spelt
`0 1 true false TRUE FALSE True False`; `char` has no converter at all); lint only words
the reason. In v3 integers are read by `std::stoi`, which skips blanks, takes a sign and
the leading digits. A NodeStatus is spelt as BT.CPP prints it. A `{key}` value is a
blackboard reference, not a literal (`btverify.pointer.skips_creation_check`, as
`createNodeFromXML` tells them); an empty value (Groot 1 writes one for every port left
blank) is not checked. Types lint does not know (strings, `BT::Any`, user types) accept
anything.
"""

from __future__ import annotations

from btverify.convert import (
    INT64, INTEGER_BOUNDS, NOT_FROM_STRING, REAL_TYPES, UINT64_TYPES, ConversionError,
    from_chars_signed, from_chars_unsigned, from_string, stol,
)
from btverify.pointer import skips_creation_check

_STATUSES = {"BT::NodeStatus", "NodeStatus"}
_STATUS_NAMES = {3: ("IDLE", "RUNNING", "SUCCESS", "FAILURE"),
                 4: ("IDLE", "RUNNING", "SUCCESS", "FAILURE", "SKIPPED")}


def conversion_error(value: str, type_name: str | None, version: int) -> str | None:
    """Why BT.CPP `version` cannot convert literal `value` to `type_name`, else None."""
    if type_name is None or value == "" or skips_creation_check(value):
        return None
    name = type_name.strip()
    if name in NOT_FROM_STRING:
        return f"BehaviorTree.CPP has no convertFromString<{name}>: no text converts to it"
    if name in _STATUSES:
        names = _STATUS_NAMES[version]
        if value not in names:
            return f"'{value}' is not a NodeStatus (one of {', '.join(names)})"
        return None
    if name in INTEGER_BOUNDS:
        return _integer_error(value, name, version)
    if name in REAL_TYPES or name == "bool":
        try:
            from_string(value, name)
        except ConversionError:
            return (f"'{value}' is not a number" if name in REAL_TYPES
                    else f"'{value}' is not a bool (use true or false)")
    return None


def _integer_error(value: str, type_name: str, version: int) -> str | None:
    low, high = INTEGER_BOUNDS[type_name]
    if version == 3:
        number = stol(value, INT64)
    elif type_name in UINT64_TYPES:
        number = from_chars_unsigned(value)
    else:
        number = from_chars_signed(value)
    if number is None:
        return f"'{value}' is not an integer"
    if not low <= number <= high:
        return f"{number} is out of range for {type_name} ({low}..{high})"
    return None
