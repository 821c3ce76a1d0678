"""Blackboard entries and the rules for storing a script's value into one.

BT.CPP keeps, for each entry, the value (a `BT::Any`, possibly empty), the C++ type of
that value, and the type the entry was declared with (a port type, or `AnyTypeAllowed`
for entries a script or an untyped write created). `assign` is BT.CPP 4.8.2's
`ExprAssignment` for `:=` and `=` (`include/behaviortree_cpp/scripting/operators.hpp`);
`copy_into` is `Any::copyInto` (`utils/safe_any.hpp`), which the compound assignments
use. The executor calls them too, so that an entry is typed the same way everywhere:

* the first value of an untyped entry decides its type;
* afterwards the entry keeps its type: an int entry takes `n + 0.0` as the int `n`, but
  refuses 2.5; a string entry refuses numbers;
* a string stored into a numeric entry is read as a number (`true`/`false`, an enum
  name, or `std::stod`) and the entry then holds a double.

`write_from_outside` is `Blackboard::set<T>` (`blackboard.h`): how a value written by
C++ code (or a scenario) is stored, which follows the entry's *declared* type instead.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from btverify.convert import INTEGER_TYPES, REAL_TYPES, STRING_TYPE, ConversionError, from_string

from btverify.script.errors import ScriptRuntimeError
from btverify.script.values import (
    EMPTY, MaybeValue, Value, cpp_type_of, is_number, is_string, string_to_double,
    to_double, to_int64,
)

STORED_AS_INTEGER = INTEGER_TYPES | {"bool"}
"""C++ types a script value is stored into as an integer (`int64_t` / `uint64_t`):
`btverify.convert.INTEGER_TYPES` and `bool`."""

EnumLookup = Callable[[str], "int | None"]


@dataclass(frozen=True)
class Entry:
    """One blackboard entry.

    `value` is `EMPTY` for an entry that exists without a value. `cpp_type` is the
    demangled C++ type of the value (`long` for a script integer, `int` for one written
    with `set<int>`, `bool`, `double`, `std::string`); None means "as `value` implies".
    `declared` is the type the entry was created with (a port's type), None when any
    type is allowed.
    """

    value: MaybeValue
    cpp_type: str | None = None
    declared: str | None = None

    @property
    def type_name(self) -> str:
        """The C++ type BT.CPP names in messages about this entry."""
        if self.cpp_type is not None:
            return self.cpp_type
        if self.value is EMPTY and self.declared is not None:
            return self.declared
        return cpp_type_of(self.value)


def _wrapped(entry_key: str, entry: Entry, detail: str) -> ScriptRuntimeError:
    return ScriptRuntimeError(
        f"Error assigning a value to entry [{entry_key}] with type [{entry.type_name}]. "
        f"\n{detail}")


def string_to_number(text: str, enum_value: EnumLookup | None = None) -> float:
    """BT.CPP `StringToDouble`: `true` -> 1, `false` -> 0, an enum name -> its value,
    otherwise `std::stod`."""
    if text == "true":
        return 1.0
    if text == "false":
        return 0.0
    if enum_value is not None:
        number = enum_value(text)
        if number is not None:
            return float(number)
    return string_to_double(text)


def convert_from_string(declared: str, text: str) -> Value | None:
    """A declared type's `convertFromString` (`btverify.convert.from_string`), or None
    when BT.CPP has none for it; a bool is the integer 0 or 1. A failed conversion is
    the engine's error: in the script for integers and booleans, bare for `stod`."""
    if not (declared == STRING_TYPE or declared in STORED_AS_INTEGER
            or declared in REAL_TYPES):
        return None
    try:
        value = from_string(text, declared)
    except ConversionError as error:
        raise ScriptRuntimeError(str(error), in_script=declared not in REAL_TYPES) from None
    return int(value) if isinstance(value, bool) else value


def copy_into(entry: Entry, value: Value, value_type: str | None = None) -> Entry:
    """`Any::copyInto`: store `value` keeping the entry's type; bare BT.CPP errors."""
    if entry.value is EMPTY:
        return Entry(value, value_type or cpp_type_of(value), entry.declared)
    held = entry.value
    if isinstance(held, str) and isinstance(value, str):
        return Entry(value, entry.cpp_type, entry.declared)
    if is_number(held) and is_number(value):
        if isinstance(held, int):
            return Entry(to_int64(value), entry.cpp_type, entry.declared)
        return Entry(to_double(value), entry.cpp_type, entry.declared)
    raise ScriptRuntimeError("Any::copyInto fails", in_script=False)


def assign(key: str, entry: Entry, value: MaybeValue, value_type: str | None = None,
           op: str = ":=", enum_value: EnumLookup | None = None) -> Entry:
    """The entry after the script assignment `key op value` (`op` is `:=` or `=`).

    `entry` is the entry as it is (for `:=` on a missing key, the new empty untyped
    entry). `value_type` is the C++ type of `value` (default: what the value implies).
    Raises `ScriptRuntimeError` with BT.CPP's message when the value does not fit.
    """
    value_type = value_type or cpp_type_of(value)
    if value is EMPTY:
        raise ScriptRuntimeError(f"The right operand of the operator [{op}] is not initialized")
    if entry.value is EMPTY and entry.declared is None:
        return Entry(value, value_type)
    if is_string(value) and not is_string(entry.value):
        converted = (convert_from_string(entry.declared, value)
                     if entry.declared is not None else None)
        if converted is not None:
            return Entry(converted, entry.cpp_type, entry.declared)
        if is_number(entry.value):
            return Entry(string_to_number(value, enum_value), "double", entry.declared)
        raise _wrapped(key, entry, "The right operand is a string, "
                                   f"can't convert to {entry.type_name}")
    try:
        return copy_into(entry, value, value_type)
    except ScriptRuntimeError:
        raise _wrapped(key, entry, f"The right operand has type [{value_type}] and "
                                   f"can't be converted to [{entry.type_name}]") from None


def write_from_outside(key: str, entry: Entry | None, value: Value, cpp_type: str) -> Entry:
    """The entry after `Blackboard::set<cpp_type>(key, value)` from outside the scripts.

    * a new entry, or one declared with no type (created from a string, or by a
      script), takes the value; a non-string value also fixes its declared type;
    * a string written into a typed entry goes through `convert_from_string` (an int
      entry takes `'5'` as 5 and refuses `'abc'`);
    * a number written into a numeric, non-bool entry is converted when that is exact
      (an int entry takes 2.0 but refuses 2.5); anything else is refused.

    Raises `ScriptRuntimeError` (not `in_script`) with BT.CPP's message.
    """
    if entry is None or entry.declared is None:
        return Entry(value, cpp_type, None if cpp_type == STRING_TYPE else cpp_type)
    declared = entry.declared
    if isinstance(value, str):
        converted = convert_from_string(declared, value)
        if converted is None:
            raise ScriptRuntimeError(f"Blackboard::set({key}): no conversion from a string "
                                     f"to [{declared}]", in_script=False)
        return Entry(converted, declared, declared)
    if cpp_type == declared:
        return Entry(value, declared, declared)
    numeric = STORED_AS_INTEGER | REAL_TYPES
    if declared != "bool" and declared in numeric and cpp_type in numeric:
        try:
            stored = to_double(value) if declared in REAL_TYPES else to_int64(value)
            return Entry(stored, declared, declared)
        except ScriptRuntimeError:
            pass
    raise ScriptRuntimeError(
        f"Blackboard::set({key}): once declared, the type of a port shall not change. "
        f"Previously declared type [{declared}], current type [{cpp_type}]", in_script=False)
