"""The three ways BT.CPP 4.8.2 stores a value into a blackboard entry, with the entry's
declared and held C++ types (`btverify.compiler.entries`), over the compiler's values.

* `script_store`: a script's `:=` / `=` (`ExprAssignment`, scripting/operators.hpp):
  the first value of an untyped empty entry decides its type; a string into an entry
  holding a number goes through the entry's converter (a typed entry: its
  `convertFromString`; an untyped one: `StringToDouble`, so it then holds a double);
  otherwise `Any::copyInto`: the entry keeps its type.
* `cpp_store`: `Blackboard::set<T>` (a leaf writing an output port, a Loop's `value`):
  an untyped local entry takes T; through a SubTree's remapping, a strongly typed
  entry of another type is the LogicError of `createEntryImpl`; a string into a typed
  entry is converted.
* `any_store`: `Blackboard::set<BT::Any>` (SetBlackboard), after `parse_into` read a
  string for a non-string destination (`TypeInfo::parseString`): no conversion; an
  untyped local entry becomes a `BT::Any` entry; a strongly typed entry must have the
  held type.

A value the spec's domain cannot hold (a string in an int entry, an integer out of
range) is the abstraction's "range" error, as everywhere in the compiler.
"""

from __future__ import annotations

from btverify.compiler.entries import ANY, HELD, WEAK, EntryKey
from btverify.compiler.dynamic import string_to_number
from btverify.convert import (
    INTEGER_TYPES, REAL_TYPES, ConversionError, bool_from_string, from_string,
)
from btverify.document import Location
from btverify.ir.expr import BoolSort, EnumSort, Expr, IntSort


class Stores:
    """Typed stores for one `ScriptCompiler` (`s`)."""

    def __init__(self, scripts):
        self.s = scripts
        self.c = scripts.c
        self.m = scripts.c.m
        self.e = scripts.entries

    # ---- helpers
    def held(self, cpp_type: str) -> Expr:
        return self.m.const(cpp_type if cpp_type in HELD.values_ else "double", HELD)

    def declared_is(self, entry: EntryKey, *types: str) -> Expr:
        m = self.m
        known = [t for t in types if t in self.e.declared_sort.values_]
        return m.or_(*(m.eq(self.e.declared(entry), self.e.declared_const(t)) for t in known))

    def numeric_entry(self, entry: EntryKey, where: Location | None) -> bool:
        return not isinstance(self.e.variable(entry, where).sort, EnumSort)

    def store(self, entry: EntryKey, value, held: Expr, g: Expr, where: Location | None,
              declared: Expr | None = None) -> None:
        """Write `value` (held type `held`) under `g`; a value the domain cannot hold is
        a range error."""
        sort = self.e.variable(entry, where).sort
        if g.is_false:
            return
        if isinstance(sort, (IntSort, BoolSort)) == self.s.is_string(value):
            shown = "a string" if self.s.is_string(value) else "a number"
            self.c.error(f"{entry[1]} would hold {shown}, its domain is {sort}", g, where,
                         kind="range")
            return
        self.s.assign(entry, value, g, where)
        self.e.set_types(entry, held, g, declared)

    def text_value(self, text: str, cpp_type: str, entry: EntryKey, g: Expr,
                   where: Location | None, message) -> Expr | None:
        """`convertFromString<cpp_type>(text)` as a value of the entry's sort, or None
        after recording its error (`message(detail)`) under `g`."""
        m = self.m
        try:
            value = (bool_from_string(text) if cpp_type == "bool"
                     else from_string(text, cpp_type))
        except ConversionError as error:
            self.c.error(message(str(error)), g, where)
            return None
        if not isinstance(value, (bool, int, float, str)):
            self.c.error(f"{entry[1]} would hold a {cpp_type}, which the verifier does not "
                         "model", g, where, kind="range")
            return None
        if isinstance(value, float):
            if not value.is_integer():
                self.c.error(f"{entry[1]} would hold {value}, not an integer", g, where,
                             kind="range")
                return None
            value = int(value)
        return m.const(value)

    # ---- ExprAssignment
    def script_store(self, entry: EntryKey, value, held: Expr | None, g: Expr,
                     where: Location | None, key: str) -> None:
        m, e = self.m, self.e
        held = held if held is not None else self.held("double")
        if self.s.is_string(value):
            g = self._string_into_empty_any(entry, g, where, key)
        has_value = m.and_(g, e.is_(entry, "set"))
        plain = g
        if self.s.is_string(value) and self.numeric_entry(entry, where):
            self.string_into_number(entry, value, has_value, where, key)
            self.store(entry, value, held, m.and_(g, m.not_(has_value)), where)
            return
        self.s.assign(entry, value, plain, where)
        e.set_types(entry, held, m.and_(plain, m.not_(has_value)))

    def _string_into_empty_any(self, entry: EntryKey, g: Expr, where: Location | None,
                               key: str) -> Expr:
        """A string assigned to a `BT::Any` entry without a value (what SetBlackboard
        leaves after a string): no converter, no value to convert to, so `assign`
        throws. The guard under which the assignment goes on."""
        m = self.m
        refused = m.and_(g, self.declared_is(entry, ANY), m.not_(self.e.is_(entry, "set")))
        if refused.is_false:
            return g
        self.c.error(f"Error assigning a value to entry [{key}] with type [BT::Any]. The "
                     "right operand is a string, can't convert to BT::Any", refused, where)
        return m.and_(g, m.not_(refused))

    def string_into_number(self, entry: EntryKey, value, g: Expr, where: Location | None,
                           key: str) -> None:
        """A string assigned to an entry holding a number: its converter."""
        m = self.m
        if not hasattr(value, "text"):
            self.c.error(f"{key}: a string the abstraction built, stored into a number",
                         g, where, kind="range")
            return
        text = value.text
        for declared in self.e.declared_sort.values_:
            guard = m.and_(g, self.declared_is(entry, declared))
            if guard.is_false:
                continue
            if declared == WEAK:
                real = string_to_number(text)
                if real is None:
                    self.c.error("Any failed string to number conversion", guard, where)
                elif not real.is_integer():
                    self.c.error(f"{key} would hold {real}, not an integer", guard, where,
                                 kind="range")
                else:
                    self.store(entry, m.const(int(real)), self.held("double"), guard, where)
            elif declared in INTEGER_TYPES or declared in REAL_TYPES or declared == "bool":
                converted = self.text_value(text, declared, entry, guard, where, str)
                if converted is not None:
                    self.store(entry, converted, self.held(declared), guard, where)
            else:
                self.c.error(f"You didn't implement the template specialization of "
                             f"convertFromString for this type: {declared}", guard, where)

    # ---- Blackboard::set<T>
    def cpp_store(self, entry: EntryKey, value, cpp_type: str, local: bool, g: Expr,
                  where: Location | None) -> None:
        m, e = self.m, self.e
        held = self.held(cpp_type)
        typed = e.declared_const(cpp_type)
        absent = m.and_(g, e.is_(entry, "absent"))
        present = m.and_(g, m.not_(e.is_(entry, "absent")))
        strong = m.and_(present, e.strongly_typed_now(entry))
        self.store(entry, value, held, absent, where,
                   e.declared_const(WEAK) if cpp_type == "std::string" else typed)
        if not local:
            if cpp_type != "std::string":
                conflict = m.and_(strong, m.not_(self.declared_is(entry, cpp_type)))
                self.c.error(f"Blackboard entry [{entry[1]}]: once declared, the type of a "
                             "port shall not change", conflict, where)
                present = m.and_(present, m.not_(conflict))
            self.store(entry, value, held, present, where)
            return
        self.store(entry, value, held, m.and_(present, m.not_(strong)), where, typed)
        if self.s.is_string(value) == self.numeric_entry(entry, where):
            mismatch = m.and_(strong, m.not_(self.declared_is(entry, cpp_type)))
            self.c.error(f"Blackboard::set({entry[1]}): once declared, the type of a port "
                         "shall not change", mismatch, where)
            strong = m.and_(strong, m.not_(mismatch))
        self.store(entry, value, held, strong, where)

    # ---- SetBlackboard: parseString, then Blackboard::set<BT::Any>
    def parse_into(self, entry: EntryKey, value, g: Expr,
                   where: Location | None) -> list[tuple[Expr, object, Expr]]:
        """`parseString` of a string `value` written into the existing, non-string
        `entry`: (condition, value or None for no value, held type) cases under `g`;
        errors recorded."""
        m = self.m
        text = getattr(value, "text", None)
        shown = text if text is not None else "..."
        cases = []
        for declared in self.e.declared_sort.values_:
            guard = m.and_(g, self.declared_is(entry, declared))
            if guard.is_false or declared == "std::string":
                continue
            if declared == WEAK:
                cases.append((guard, None, self.held("none")))
            elif declared == ANY:
                self.c.error(f"Can't convert string [{shown}] to type [BT::Any]: You didn't "
                             "implement the template specialization of convertFromString "
                             "for this type: BT::Any", guard, where)
            elif text is None:
                self.c.error(f"{entry[1]}: a string the abstraction holds, converted to "
                             f"{declared}", guard, where, kind="range")
            else:
                converted = self.text_value(
                    text, declared, entry, guard, where,
                    lambda detail, t=declared: f"Can't convert string [{text}] to type "
                                               f"[{t}]: {detail}")
                if converted is not None:
                    cases.append((guard, converted, self.held(declared)))
        return cases

    def any_store(self, entry: EntryKey, value, held: Expr, local: bool, g: Expr,
                  where: Location | None) -> None:
        """`Blackboard::set<BT::Any>` of `value` (None: no value) held as `held`."""
        m, e = self.m, self.e
        absent = m.and_(g, e.is_(entry, "absent"))
        present = m.and_(g, m.not_(e.is_(entry, "absent")))
        strong = m.and_(present, e.strongly_typed_now(entry))
        weak = m.and_(present, m.not_(strong))
        mismatch = m.and_(strong, m.not_(self.held_matches_declared(entry, held)))
        self.c.error(f"Blackboard::set({entry[1]}): once declared, the type of a port "
                     "shall not change", mismatch, where)
        strong = m.and_(strong, m.not_(mismatch))
        if value is None:
            self.empty(entry, weak, local)
            return
        self.store(entry, value, held, absent, where, self.declared_of_held(held))
        self.store(entry, value, held, weak, where, e.declared_const(ANY) if local else None)
        self.store(entry, value, held, strong, where)

    def empty(self, entry: EntryKey, g: Expr, local: bool) -> None:
        """The entry keeps no value (a `set<Any>` of an empty Any); a local untyped
        entry becomes `BT::Any`."""
        if g.is_false:
            return
        self.e.clear(entry, g)
        self.e.set_types(entry, self.m.const("none", HELD), g,
                         self.e.declared_const(ANY) if local else None)

    def held_matches_declared(self, entry: EntryKey, held: Expr) -> Expr:
        m = self.m
        return m.or_(*(m.and_(m.eq(held, m.const(t, HELD)), self.declared_is(entry, t))
                       for t in HELD.values_ if t != "none"))

    def declared_of_held(self, held: Expr) -> Expr:
        m = self.m
        cases = [(m.eq(held, m.const(t, HELD)), self.e.declared_const(t))
                 for t in HELD.values_ if t in self.e.declared_sort.values_]
        return m.ite_chain(cases, self.e.declared_const(WEAK))
