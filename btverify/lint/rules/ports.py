"""Ports: names the node type does not declare, required ports left out, and literal
values that cannot be converted to the port's type.

BT.CPP 4 refuses an attribute that is not in the node's `providedPorts()` when it builds
the tree (`a port with name [threshold] is found in the XML ... but not in the
providedPorts()`), so for a builtin that is an error; against a TreeNodesModel, which may
lag behind the C++ code, a warning. A v3 port name in a v4 file names its v4 successor.
`<SubTree>` attributes are remappings, never unknown. Port values are only checked when
they are literals: a `{key}` is converted when the tree runs, a script when it is parsed.
"""

from __future__ import annotations

from typing import Iterator

from btverify import catalogue
from btverify.lint.context import REGISTRY_ORIGINS, LintContext, is_subtree, registration_id
from btverify.lint.filled_ports import filled_by_nav2
from btverify.lint.finding import Finding, Rule
from btverify.lint.values import conversion_error

UNKNOWN_PORT = Rule("unknown-port", "attribute that is not a port of the node type", "error")
V3_PORT = Rule("v3-port", "BT.CPP v3 port name in a v4 file", "error")
MISSING_PORT = Rule("missing-port", "required input port not given", "error")
PORT_TYPE = Rule("port-type", "literal port value that does not convert to the port type",
                 "error")
RULES = (UNKNOWN_PORT, V3_PORT, MISSING_PORT, PORT_TYPE)


def check(context: LintContext) -> Iterator[Finding]:
    for _, node in context.nodes():
        if is_subtree(node):
            yield from _subtree_ports(context, node)
            continue
        declaration = context.declaration(node)
        if declaration is None or declaration.ports is None:
            continue
        severity = ("error" if declaration.origin in ("builtin", "spec node")
                    else "warning")
        given = dict(node.ports)
        for name, value in node.ports:
            declared = declaration.port(name)
            if declared is None:
                yield _unknown(context, node, name, declaration, severity)
                continue
            problem = conversion_error(value, declared.type, context.version)
            if problem is not None:
                yield Finding(node.location, "error",
                              f"port '{name}' of '{declaration.id}' is {declared.type}: "
                              f"{problem}", PORT_TYPE.id)
        for declared in declaration.ports:
            if declared.name not in given and _required(declaration, declared):
                yield Finding(node.location, severity,
                              f"'{declaration.id}' needs input port '{declared.name}'",
                              MISSING_PORT.id,
                              hint=f"add {declared.name}=\"...\" (a value or a {{key}})")


def _required(declaration, declared) -> bool:
    """A port the node cannot do without: what the registry says of a builtin's or a
    pack node's port (and of a spec node's, its target's), else an input without a
    default of a model; unless the application fills it (a pack port marked `filled`,
    a port Nav2 fills, `btverify.lint.filled_ports`)."""
    if declaration.origin in REGISTRY_ORIGINS:
        return declared.required and not declared.filled
    return (declared.direction == "input" and declared.default is None
            and not filled_by_nav2(declaration.id, declared.name))


def _unknown(context, node, name, declaration, severity) -> Finding:
    node_id = registration_id(node)
    successor = catalogue.renamed_port(node_id, name)
    if context.version == 4 and successor is not None:
        return Finding(node.location, "error",
                       f"'{name}' is the BT.CPP v3 name of this port of '{node_id}'",
                       V3_PORT.id, hint=f"use '{successor}'")
    known = ", ".join(p.name for p in declaration.ports) or "none"
    return Finding(node.location, severity,
                   f"'{declaration.id}' has no port '{name}' (its ports: {known})",
                   UNKNOWN_PORT.id)


def _subtree_ports(context: LintContext, node) -> Iterator[Finding]:
    """`__shared_blackboard` is v3; BT.CPP 4 accepts it and ignores it."""
    if context.version == 4 and node.port("__shared_blackboard") is not None:
        yield Finding(node.location, "warning",
                      "'__shared_blackboard' is ignored by BT.CPP 4: this subtree gets its "
                      "own blackboard", V3_PORT.id,
                      hint="use _autoremap=\"true\" or remap each port")
    if context.version == 4 and node.port("__autoremap") is not None:
        yield Finding(node.location, "error",
                      "'__autoremap' is the BT.CPP v3 spelling", V3_PORT.id,
                      hint="use '_autoremap'")
    flag = "_autoremap" if context.version == 4 else "__autoremap"
    value = node.port(flag)
    if value is not None:
        problem = conversion_error(value, "bool", context.version)
        if problem is not None:
            yield Finding(node.location, "error", f"{flag}: {problem}", PORT_TYPE.id)
