"""Open string domains list the string literals the tree stores.

`<other>` of an open domain stands for every string the domain does not list. A literal
the tree writes into an entry (`s := 'd'` in a script, `SetBlackboard value="d"`) that
the domain does not list would become `<other>`, and reading it back would compare it as
any unlisted string: a Switch `case_4="1"` could then match it, where BT.CPP compares
`d` and does not. So every open domain of the spec lists, after its own strings, the
string literals the tree's scripts assign and SetBlackboard writes, in the order they
first appear. The runs are the same; `<other>` still stands for every string not listed
(one that comes from outside the tree), so no behaviour is lost.
"""

from __future__ import annotations

import dataclasses

from btverify.compiler.parsed import ParsedScripts
from btverify.instance import InstanceTree
from btverify.pointer import pointer_key
from btverify.script import ast
from btverify.script.errors import ScriptSyntaxError
from btverify.script.sites import scripts_of
from btverify.script.walk import walk
from btverify.spec.model import EnumDomain, Environment


def stored_strings(tree: InstanceTree, parsed: ParsedScripts) -> tuple[str, ...]:
    """The string literals that `tree` writes into entries, in order of appearance: in
    the value of every script assignment, and the literal `value` of SetBlackboard. A
    script that does not parse stores nothing here (the compiler reports it)."""
    found: dict[str, None] = {}
    version = tree.document.format_version
    for inst in tree.nodes:
        node = inst.node
        if inst.id == "SetBlackboard":
            value = node.port("value")
            if value is not None and pointer_key(value) is None:
                found.setdefault(value)
        for _, text in scripts_of(node, inst.id, version):
            try:
                program = parsed.parse(text, node.location, statements=True)
            except ScriptSyntaxError:
                continue
            for assign in walk(program):
                if isinstance(assign, ast.Assign):
                    found.update((literal.value, None) for literal in walk(assign.value)
                                 if isinstance(literal, ast.Literal)
                                 and isinstance(literal.value, str))
    return tuple(found)


def with_stored_strings(env: Environment, strings: tuple[str, ...]) -> Environment:
    """`env` whose open string domains also list `strings` (after their own)."""
    domains = dict(env.blackboard_domains)
    changed = False
    for key, domain in domains.items():
        if isinstance(domain, EnumDomain) and domain.open:
            extra = tuple(s for s in strings if s not in domain.values)
            if extra:
                domains[key] = EnumDomain(tuple(domain.values) + extra, open=True)
                changed = True
    return dataclasses.replace(env, blackboard_domains=domains) if changed else env
