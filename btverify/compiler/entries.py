"""Blackboard entries as state: a value, whether the entry exists and holds a value,
and which nodes have seen its latest write.

BT.CPP's blackboard (src/blackboard.cpp, `btverify.executor.blackboard`) distinguishes
three conditions of an entry, and the difference is observable:

* **absent**: no entry. A script reading it throws `Variable not found`, `x = v` throws
  (only `:=` creates), `SetBlackboard value="{x}"` throws, a port `{x}` cannot be read;
* **empty**: the entry exists without a value. `createTree` creates one for every port
  remapped to a key (`in="{x}"`); using its value in a script throws (`... is not
  initialized`), `SetBlackboard value="{x}"` returns FAILURE;
* **set**: it holds a value.

An entry starts *set* when the spec gives it an initial value (written before the tree
is built), else *empty* when some node's port is remapped to it, else *absent*. It
becomes set by every write and absent by `UnsetBlackboard`. The compiler keeps a
`presence.<entry>` state variable (sort `PRESENCE`) only for entries that can be other
than set; the value variable `bb.<entry>` of an entry that is not set holds its sort's
first value, so that states do not differ by what cannot be read.

Types (docs/semantics/SEMANTICS.md §9, src/blackboard.cpp): BT.CPP keeps with each entry the type it
was declared with (`declared.<entry>`: `BT::AnyTypeAllowed` for an entry created by a
script or by a string written from outside, `BT::Any` after SetBlackboard wrote into such
an entry, else the C++ type that fixed it) and the C++ type of the value it holds
(`held.<entry>`, sort `HELD`: an `int` from outside, a script's `long` or `double`, ...,
"none" without a value). Both are state, so that a copy of a `long` into an `int`
entry is the error it is in BT.CPP, and a condition or a Switch reads the value as its
type says.

Watchers (WasEntryUpdated, SkipUnlessUpdated, WaitValueUpdate) compare the entry's
sequence id, which every write increments, with the one they saw last. The compiler
keeps one flag `updated.<watcher uid>` per watcher: "written since this node last
looked", set by every write of the watched entry, cleared when the node looks at an
existing entry, initially true when the entry was written before the tree was built.
This is exact as long as the watched entry is never removed (a removed entry restarts
its sequence ids); `Entries.watch` refuses a watched entry that an UnsetBlackboard of
the tree can remove.
"""

from __future__ import annotations

from dataclasses import dataclass

from btverify.compiler.context import TickContext
from btverify.compiler.domains import domain_sort, value_of
from btverify.compiler.variables import Entry, EntryDeclared, EntryHeld, EntryPresence
from btverify.document import Location, NodeKind
from btverify.errors import InputError
from btverify.instance import Instance
from btverify.ir.expr import EnumSort, Expr
from btverify.pointer import remapped_key
from btverify.spec.model import Environment

PRESENCE = EnumSort("presence", ("absent", "empty", "set"))
HELD = EnumSort("held type", ("none", "int", "long", "double", "bool", "std::string"))
"""The C++ type of the value an entry holds ("none": no value)."""
WEAK = "BT::AnyTypeAllowed"
ANY = "BT::Any"
FIXED_DECLARED = (WEAK, ANY, "int", "long", "double", "bool", "std::string")


def declared_of(cpp_type: str | None) -> str:
    """The declared type BT.CPP keeps for an entry created with `cpp_type`."""
    return WEAK if cpp_type in (None, WEAK, "") else cpp_type


def strongly_typed(declared: str) -> bool:
    return declared not in (WEAK, ANY)


def initial_held(value) -> str:
    """The C++ type a spec's initial value is written with (`Blackboard::set<T>`)."""
    if isinstance(value, bool):
        return "bool"
    if isinstance(value, int):
        return "int"
    return "std::string"

EntryKey = tuple[int, str]
"""(scope, key): scope 0 is the root blackboard, else the uid of a SubTree instance."""


def variable_name(entry: EntryKey) -> str:
    return Entry(*entry).name


@dataclass
class Watcher:
    """A node watching an entry: its flag variable and the entry."""

    flag: str
    entry: EntryKey


class Entries:
    """The blackboard entries of one compilation. `resolve(scope, key, root, where)` is
    the remapping (`ScriptCompiler.resolve`); `port_entries` and `removable` are the
    entries created by ports at build time and those an UnsetBlackboard can remove;
    `port_types` the C++ types of the tree's ports, which a write through a port gives
    the entry it writes."""

    def __init__(self, c: TickContext, env: Environment, port_entries: dict[EntryKey, str],
                 removable: set[EntryKey], clearable: set[EntryKey] = frozenset(),
                 port_types: frozenset[str] = frozenset()):
        self.c = c
        self.env = env
        self.port_entries = port_entries
        self.removable = removable
        self.clearable = clearable
        self.declared_sort = EnumSort("declared type", tuple(dict.fromkeys(
            FIXED_DECLARED + tuple(declared_of(t) for t in port_entries.values())
            + tuple(sorted(declared_of(t) for t in port_types)))))
        self.watchers: dict[EntryKey, list[Watcher]] = {}
        self.watcher_of: dict[int, Watcher] = {}  # by uid of the watching node

    # ---- declaration
    def initially_set(self, entry: EntryKey) -> bool:
        return entry[0] == 0 and entry[1] in self.env.blackboard

    def variable(self, entry: EntryKey, where: Location | None) -> Expr:
        """The value variable of `entry`, declared (with its presence) on first use."""
        name = variable_name(entry)
        c = self.c
        if name in c.state_vars:
            return c.m.var(name, c.state_vars[name].sort)
        scope, key = entry
        domain = self.env.blackboard_domains.get(key)
        if domain is None:
            known = ", ".join(sorted(self.env.blackboard_domains)) or "none"
            raise InputError(f"blackboard entry \"{key}\" has no domain in the spec",
                             where, hint=f"declare it under [blackboard] (declared: {known})")
        sort = domain_sort(name, domain)
        label = f"blackboard entry {key}" + (f" (scope {scope})" if scope else "")
        if self.initially_set(entry):
            value = self.env.blackboard[key]
            initial, presence = value_of(sort, value), "set"
            held = initial_held(value)
            declared = WEAK if held == "std::string" else held
        else:
            initial = sort.values()[0]
            presence = "empty" if entry in self.port_entries else "absent"
            held, declared = "none", declared_of(self.port_entries.get(entry))
        var = c.state(Entry(*entry), sort, label, initial)
        if presence != "set" or entry in self.removable or entry in self.clearable:
            c.state(EntryPresence(*entry), PRESENCE, f"whether {label} exists and "
                    "holds a value", presence)
        c.state(EntryHeld(*entry), HELD, f"C++ type of the value of {label}", held)
        c.state(EntryDeclared(*entry), self.declared_sort, f"declared type of {label}",
                declared)
        return var

    def held(self, entry: EntryKey) -> Expr:
        """The C++ type (sort `HELD`) of the value `entry` holds now."""
        self.variable(entry, None)
        return self.c.get(EntryHeld(*entry).name)

    def declared(self, entry: EntryKey) -> Expr:
        """The type `entry` is declared with now (sort `declared_sort`)."""
        self.variable(entry, None)
        return self.c.get(EntryDeclared(*entry).name)

    def held_is(self, entry: EntryKey, *types: str) -> Expr:
        m = self.c.m
        return m.or_(*(m.eq(self.held(entry), m.const(t, HELD)) for t in types))

    def declared_const(self, cpp_type: str) -> Expr:
        """`cpp_type` as a value of `declared_sort` (a type the sort does not list is
        never equal to an entry's declared type: the first value stands in, compared
        only through `strongly_typed_now`)."""
        if cpp_type not in self.declared_sort.values_:
            raise InputError(f"the verifier does not know the C++ type {cpp_type}", None)
        return self.c.m.const(cpp_type, self.declared_sort)

    def strongly_typed_now(self, entry: EntryKey) -> Expr:
        m = self.c.m
        declared = self.declared(entry)
        return m.not_(m.or_(m.eq(declared, self.declared_const(WEAK)),
                            m.eq(declared, self.declared_const(ANY))))

    def set_types(self, entry: EntryKey, held: Expr, g: Expr,
                  declared: Expr | None = None) -> None:
        """Under `g`: `entry` now holds a value of C++ type `held` (and is declared
        `declared`, when given)."""
        self.variable(entry, None)
        self.c.set(EntryHeld(*entry).name, held, g)
        if declared is not None:
            self.c.set(EntryDeclared(*entry).name, declared, g)

    @staticmethod
    def presence_name(entry: EntryKey) -> str:
        return EntryPresence(*entry).name

    def presence(self, entry: EntryKey) -> Expr:
        """The presence of `entry` now (the constant "set" when it is always set)."""
        name = self.presence_name(entry)
        if name in self.c.state_vars:
            return self.c.get(name)
        return self.c.m.const("set", PRESENCE)

    def is_(self, entry: EntryKey, *conditions: str) -> Expr:
        m = self.c.m
        now = self.presence(entry)
        return m.or_(*(m.eq(now, m.const(s, PRESENCE)) for s in conditions))

    # ---- reading and writing
    def read(self, entry: EntryKey, g: Expr, where: Location | None) -> Expr:
        """The value, for a script: reading an entry that does not hold one is the
        run-time error BT.CPP throws there."""
        var = self.variable(entry, where)
        c, m = self.c, self.c.m
        key = entry[1]
        c.error(f"Variable not found: {key}", m.and_(g, self.is_(entry, "absent")), where)
        c.error(f"the blackboard entry [{key}] has no value (it is not initialized)",
                m.and_(g, self.is_(entry, "empty")), where)
        return c.get(var.value)

    def write(self, entry: EntryKey, value: Expr, g: Expr) -> None:
        """Store `value` (already of the entry's sort) under `g`: the entry is set and
        every watcher of it sees a new write."""
        c = self.c
        name = variable_name(entry)
        c.set(name, value, g)
        presence = self.presence_name(entry)
        if presence in c.state_vars:
            c.set(presence, c.m.const("set", PRESENCE), g)
        for watcher in self.watchers.get(entry, ()):
            c.set(watcher.flag, c.m.TRUE, g)

    def clear(self, entry: EntryKey, g: Expr) -> None:
        """Under `g`, `entry` exists without a value (a `clearable` entry)."""
        var = self.variable(entry, None)
        c = self.c
        c.set(self.presence_name(entry), c.m.const("empty", PRESENCE), g)
        c.set(var.value, c.m.const(var.sort.values()[0], var.sort), g)
        for watcher in self.watchers.get(entry, ()):
            c.set(watcher.flag, c.m.TRUE, g)

    def remove(self, entry: EntryKey, g: Expr, where: Location | None) -> None:
        """`Blackboard::unset` under `g`: absent, value back to the sort's first value."""
        var = self.variable(entry, where)
        c = self.c
        c.set(self.presence_name(entry), c.m.const("absent", PRESENCE), g)
        c.set(var.value, c.m.const(var.sort.values()[0], var.sort), g)
        self.set_types(entry, c.m.const("none", HELD), g, self.declared_const(WEAK))

    # ---- watchers
    def watch(self, inst: Instance, entry: EntryKey) -> Watcher:
        """Declare the "written since last looked" flag of `inst` for `entry`."""
        if entry in self.removable:
            raise InputError(f"{inst.id} watches the entry \"{entry[1]}\", which an "
                             "UnsetBlackboard of this tree can remove",
                             inst.node.location,
                             hint="BT.CPP restarts the sequence ids of a re-created entry; "
                                  "the verifier does not model that: check this tree "
                                  "with the executor (btverify run)")
        self.variable(entry, inst.node.location)
        flag = self.c.bool_state(inst, "updated", f"{entry[1]} written since last looked",
                                 self.initially_set(entry))
        watcher = Watcher(flag, entry)
        self.watchers.setdefault(entry, []).append(watcher)
        self.watcher_of[inst.uid] = watcher
        return watcher

    def look(self, inst: Instance, g: Expr) -> Expr:
        """What the watcher `inst` sees under `g`: TRUE when the entry exists and was
        written since it last looked (it then has looked). An absent entry is not updated
        and is not looked at."""
        c, m = self.c, self.c.m
        watcher = self.watcher_of[inst.uid]
        exists = m.not_(self.is_(watcher.entry, "absent"))
        updated = m.and_(exists, c.get(watcher.flag))
        c.set(watcher.flag, m.FALSE, m.and_(g, exists))
        return updated


def entries_created_by_ports(tree_nodes, resolve, port_type) -> dict[EntryKey, str]:
    """The entries `createTree` creates empty, with the C++ type of the first port that
    names each (`port_type(inst, port)`, None when untyped): every port `{key}` / `{=}`
    of a node that is not a SubTree, resolved through remapping
    (`btverify.executor.build`)."""
    created: dict[EntryKey, str] = {}
    for inst in tree_nodes:
        if inst.kind is NodeKind.SUBTREE:
            continue
        for port, text in inst.node.ports:
            key = remapped_key(port, text)
            if key is None:
                continue
            target = resolve(inst.scope, key.lstrip("@"), key.startswith("@"),
                             inst.node.location)
            if isinstance(target, tuple) and target not in created:
                created[target] = declared_of(port_type(inst, port))
    return created
