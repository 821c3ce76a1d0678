"""LoopInt, LoopBool, LoopDouble, LoopString (BT.CPP include/behaviortree_cpp/
decorators/loop_node.h; ports `queue`, `value`, `if_empty` default SUCCESS).

Only a static queue (`queue="1;2;3"`, read by `btverify.convert.from_string`) is
compiled: it is copied each time the node is ticked while IDLE, which the state keeps
as `popped.<uid>`, how many items of the copy have been popped. Before its first tick
from IDLE the node holds no copy (BT.CPP's `current_queue_` starts null): a node whose
status a pre-condition set (`_successIf`, `_failureIf`: no `tick()`) and that its parent
ticks again without resetting it pops nothing and returns `if_empty`, so `popped`
starts at the queue's length, as if every item had been popped. A `{key}` queue is the
blackboard's list, which the spec cannot give a domain to: an `InputError` (refused, not
guessed). Each tick, if the child is not running, the next item is popped into the
entry of `value`; with nothing popped and no running child the result is `if_empty`.
Otherwise the node sets itself RUNNING (when IDLE), ticks the child (a completed child
is reset) and returns FAILURE after a child FAILURE, else RUNNING (also after SKIPPED,
which uses up the item). Halting resets the child (the generic decorator halt); the
queue copy and the "child running" memory are renewed at the next tick from IDLE.
LoopDouble items must be integers (the verifier has no reals).
"""

from __future__ import annotations

from btverify import catalogue
from btverify.compiler.context import NodeCompiler, TickContext
from btverify.compiler.scripts import Text
from btverify.convert import ConversionError, from_string
from btverify.errors import InputError
from btverify.instance import Instance
from btverify.ir.expr import Expr
from btverify.pointer import pointer_key

_RESULTS = ("SUCCESS", "FAILURE", "RUNNING", "SKIPPED")


class LoopCompiler(NodeCompiler):
    source = "include/behaviortree_cpp/decorators/loop_node.h"

    def __init__(self, item_type: str):
        self.item_type = item_type  # "int", "bool", "double" or "string"

    def items(self, inst: Instance) -> list:
        text = inst.node.port("queue") or ""
        if pointer_key(text) is not None:
            raise InputError(f"{inst.id} queue=\"{text}\": a queue read from the blackboard "
                             "is not supported by the verifier", inst.node.location,
                             hint="the spec cannot describe a list entry; give the queue "
                                  "literally, e.g. queue=\"1;2;3\"")
        queue_type = next(p.type for p in catalogue.builtin(inst.id, 4).ports
                          if p.name == "queue")
        try:
            items = from_string(text, queue_type)
        except ConversionError:
            raise InputError(f"The port with name \"queue\" and value \"{text}\" can not be "
                             f"converted to {queue_type}", inst.node.location,
                             hint="BehaviorTree.CPP refuses to create this tree") from None
        return [self.item(inst, item) for item in items]

    def item(self, inst: Instance, item):
        """A queue item as the compiler holds it: a `Text`, a bool or an integer."""
        if self.item_type == "string":
            return Text(item)
        if isinstance(item, float):
            if not item.is_integer():
                raise InputError(f"{inst.id}: queue item {item} must be an integer for "
                                 "verification", inst.node.location,
                                 hint="the verifier has no real numbers")
            return int(item)
        return item

    def if_empty(self, inst: Instance) -> str:
        text = (inst.node.port("if_empty") or "SUCCESS").strip()
        if text not in _RESULTS:
            raise InputError(f"{inst.id}: if_empty=\"{text}\" is not a status",
                             inst.node.location, hint="use SUCCESS, FAILURE or SKIPPED")
        return text

    def declare(self, c: TickContext, inst: Instance) -> None:
        items = len(self.items(inst))
        c.int_state(inst, "popped", items, "items popped from the queue", init=items)
        c.bool_state(inst, "child_running", "child running")

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        items = self.items(inst)
        popped, running = f"popped.{inst.uid}", f"child_running.{inst.uid}"
        idle = m.and_(g, c.is_(c.status(inst), "IDLE"))
        c.set(running, m.FALSE, idle)
        c.set(popped, m.const(0), idle)
        pops = m.and_(g, m.not_(c.get(running)), m.lt(c.get(popped), m.const(len(items))))
        if items:
            self.write_value(c, inst, items, pops)
        c.set(popped, m.add(c.get(popped), m.const(1)), pops)
        empty = m.and_(g, m.not_(pops), m.not_(c.get(running)))
        ticks = m.and_(g, m.not_(empty))
        c.set_status(inst, c.S("RUNNING"), m.and_(ticks, idle))
        result = c.tick(inst.children[0], ticks)
        c.set(running, c.is_(result, "RUNNING"), ticks)
        looped = m.ite(c.is_(result, "FAILURE"), c.S("FAILURE"), c.S("RUNNING"))
        return m.ite(empty, c.S(self.if_empty(inst)), looped)

    def write_value(self, c: TickContext, inst: Instance, items: list, g: Expr) -> None:
        m = c.m
        text = inst.node.port("value")
        entry = c.scripts.port_entry(inst, text) if text is not None else None
        if entry is None:
            raise InputError(f"{inst.id} needs its output port value=\"{{key}}\"",
                             inst.node.location)
        index = c.get(f"popped.{inst.uid}")
        item_type = "std::string" if self.item_type == "string" else self.item_type
        local = c.scripts.is_local(inst, text, entry)
        for k, item in enumerate(items):
            value = item if isinstance(item, Text) else m.const(item)
            c.scripts.stores.cpp_store(entry, value, item_type, local,
                                       m.and_(g, m.eq(index, m.const(k))), inst.node.location)


LOOPS = {f"Loop{name.capitalize()}": LoopCompiler(name)
         for name in ("int", "bool", "double", "string")}
