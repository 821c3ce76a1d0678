"""PersistentSequence (Nav2 nav2_behavior_tree/plugins/control/persistent_sequence.cpp,
main 2f741fdd); the executor's `btverify.executor.nav2.persistent_sequence`,
symbolically.

The node has no memory of its own: its place is the blackboard entry its port
`current_child_idx` names. Each tick reads it once as `getInput<int>` (the entry's value
when it holds one; an entry without a value, or a port without a key or literal, is the
"Missing required input" error; a negative index the out-of-bounds error), then the
loop unrolls into one round per child, the child of a round the one at the (local)
index. Every SUCCESS or SKIPPED writes the next index, FAILURE and the end write 0
(`setOutput<int>`, a blackboard write; none for a literal port). The entry must have an
integer domain in the spec; a literal must convert to an `int` (else every tick errs).
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.compiler.scripts import Text
from btverify.convert import ConversionError, integer_from_string
from btverify.errors import InputError
from btverify.executor.nav2.persistent_sequence import MISSING, NEGATIVE, PORT
from btverify.instance import Instance
from btverify.ir.expr import Expr, IntSort


class PersistentSequenceCompiler(NodeCompiler):
    source = "nav2_behavior_tree/plugins/control/persistent_sequence.cpp"

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        n = len(inst.children)
        current, readable, entry = self._read_index(c, inst)
        where = inst.node.location
        c.error(MISSING, m.and_(g, m.not_(readable)), where)
        g = m.and_(g, readable)
        c.error(NEGATIVE, m.and_(g, m.lt(current, m.const(0))), where)
        g = m.and_(g, m.ge(current, m.const(0)))
        c.set_status(inst, c.S("RUNNING"), g)
        at = g
        outcomes: list[tuple[Expr, Expr]] = []
        for _ in range(n):
            at = m.and_(at, m.lt(current, m.const(n)))
            results = [c.tick(child, m.and_(at, m.eq(current, m.const(i))))
                       for i, child in enumerate(inst.children)]
            result = m.ite_chain([(m.eq(current, m.const(i)), r)
                                  for i, r in enumerate(results[:-1])], results[-1])
            fails = m.and_(at, c.is_(result, "FAILURE"))
            c.reset_children(inst, fails)
            self._write(c, inst, entry, m.const(0), fails)
            outcomes += [(m.and_(at, c.is_(result, "RUNNING")), c.S("RUNNING")),
                         (fails, c.S("FAILURE"))]
            at = m.and_(at, c.is_(result, "SUCCESS", "SKIPPED"))
            current = m.ite(at, m.add(current, m.const(1)), current)
            self._write(c, inst, entry, current, at)
        ends = m.and_(g, m.not_(m.or_(*(guard for guard, _ in outcomes))))
        c.reset_children(inst, ends)
        self._write(c, inst, entry, m.const(0), ends)
        return m.ite_chain(outcomes, c.S("SUCCESS"))

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        c.reset_children(inst, g)

    @staticmethod
    def _read_index(c: TickContext, inst: Instance):
        """`getInput<int>("current_child_idx")`: (value, when it can be read, the entry
        it names or None for a literal)."""
        m = c.m
        text = inst.node.port(PORT)
        if text is None:
            return m.const(0), m.FALSE, None
        scripts = c.scripts
        value, readable = scripts.port_reading(inst, text)
        if isinstance(value, Text):
            try:
                return m.const(integer_from_string(value.text, "int")), m.TRUE, None
            except ConversionError:
                return m.const(0), m.FALSE, None
        if not isinstance(value.sort, IntSort):
            raise InputError(f"{inst.id}: {PORT}=\"{text}\" must name an entry with an "
                             f"integer domain for verification (its domain: {value.sort})",
                             inst.node.location,
                             hint="declare the entry as a range under [blackboard]")
        return value, readable, scripts.port_entry(inst, text)

    @staticmethod
    def _write(c: TickContext, inst: Instance, entry, value: Expr, g: Expr) -> None:
        """`setOutput<int>(current_child_idx, value)` under `g`."""
        if entry is None or g.is_false:
            return
        scripts = c.scripts
        local = scripts.is_local(inst, inst.node.port(PORT), entry)
        scripts.stores.cpp_store(entry, value, "int", local, g, inst.node.location)


PERSISTENT_SEQUENCE = PersistentSequenceCompiler()
