"""The lint rules, one module per concern. Each module exposes `RULES` (the `Rule`s whose
ids its findings carry) and `check(context) -> Iterator[Finding]`."""

from btverify.lint.rules import (blackboard, children, creation, havoc, loader_notes,
                                 node_ids, ports, reachability, refusal, script_syntax,
                                 trees)

MODULES = (loader_notes, node_ids, children, ports, script_syntax, trees, reachability,
           blackboard, havoc, creation, refusal)
