"""String entries that the spec's formulas compare with each other share their listed
strings, so that a property's equality of two entries is decided (docs/properties.md,
"Comparing two string entries").

An equality atom cannot be an input of the system: that would make the property's truth
a free choice. Two entries of different domains are compared string by string
(`btverify.compiler.strings.equal_texts`); the comparison is exact except where
`<other>` of one domain meets a string the other lists, or another `<other>`. The first
case is removed by construction: an entry with an open domain compared (directly, or
through a chain of comparisons) with others lists the strings all of them list, its
own first. A closed domain is never widened (that would change which strings leave it).
What remains undecided, two open domains both holding `<other>`, is refused by the atom
compiler (`btverify.compiler.atoms`) with a hint to close one of the domains.
"""

from __future__ import annotations

import dataclasses

from btverify.properties import ast
from btverify.script import ast as script
from btverify.spec.model import EnumDomain, Environment


def compared_entry_pairs(env: Environment) -> list[tuple[str, str]]:
    """The pairs of root blackboard keys with string domains that an equality of a
    property or an assumption compares (`x == y`, `x != @y`)."""
    domains = env.blackboard_domains
    pairs = []
    sources = [p.formula for p in env.properties.values()] + \
              [a.formula for a in env.assumptions.values()]
    for source in sources:
        for atom in ast.walk(source.tree):
            if not isinstance(atom, ast.Atom):
                continue
            for node in _script_nodes(atom.expr):
                if not isinstance(node, script.Comparison):
                    continue
                for op, a, b in zip(node.ops, node.operands, node.operands[1:]):
                    keys = [_string_key(o, domains) for o in (a, b)]
                    if op in ("==", "!=") and None not in keys and keys[0] != keys[1] \
                            and not _names_a_value(a, b, domains):
                        pairs.append((keys[0], keys[1]))
    return pairs


def with_compared_domains(env: Environment) -> Environment:
    """`env` where every open string domain of an entry compared with others lists the
    strings of all entries it is compared with (transitively): its own first, then
    those of the others in the order of their keys."""
    pairs = compared_entry_pairs(env)
    if not pairs:
        return env
    group = {key: {key} for pair in pairs for key in pair}
    for a, b in pairs:
        if group[a] is not group[b]:
            merged = group[a] | group[b]
            for key in merged:
                group[key] = merged
    domains = dict(env.blackboard_domains)
    for key, members in group.items():
        domain = domains[key]
        if not domain.open:
            continue
        union = list(domain.values)
        for other in sorted(members):
            union += [v for v in env.blackboard_domains[other].values if v not in union]
        domains[key] = EnumDomain(tuple(union), open=True)
    return dataclasses.replace(env, blackboard_domains=domains)


def _string_key(node: script.Expr, domains) -> str | None:
    if isinstance(node, script.Name) and "." not in node.key \
            and isinstance(domains.get(node.key), EnumDomain):
        return node.key
    return None


def _names_a_value(a: script.Name, b: script.Name, domains) -> bool:
    """Whether the atom compiler reads one of the names as a string the other's domain
    lists rather than as an entry: the right one when it is bare (the left one is
    then an entry), else the left one when it is bare."""
    if not b.root:
        return b.key in domains[a.key].values
    return not a.root and a.key in domains[b.key].values


def _script_nodes(expr: script.Expr):
    stack = [expr]
    while stack:
        node = stack.pop()
        yield node
        stack.extend(script.children(node))
