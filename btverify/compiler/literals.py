"""Port literals BehaviorTree.CPP refuses when it creates the tree.

`createNodeFromXML` (src/xml_parsing.cpp) converts every literal (not `{...}`) port
value of a strongly typed port with that type's `convertFromString`
(`btverify.convert`); a failure stops `createTree` with "The port with name ... can
not be converted to ...". The executor does the same (`btverify.executor.build`); the
compiler refuses such a tree with that message at the node's XML location.
"""

from __future__ import annotations

from btverify import catalogue
from btverify.convert import (
    ConversionError, checked_at_creation, from_string,
)
from btverify.document import NodeKind
from btverify.errors import InputError
from btverify.instance import InstanceTree
from btverify.pointer import skips_creation_check


def check_port_literals(tree: InstanceTree) -> None:
    """Raise the engine's creation error for the first literal a builtin (or modelled
    custom) node's typed port cannot convert."""
    for inst in tree.nodes:
        if inst.kind is NodeKind.SUBTREE:
            continue
        spec = catalogue.builtin(inst.id, 4)
        model = tree.document.models.get(inst.id)
        ports = spec.ports if spec is not None else (model.ports if model else ())
        types = {port.name: port.type for port in ports}
        for name, raw in inst.node.ports:
            cpp_type = types.get(name)
            if skips_creation_check(raw) or not checked_at_creation(cpp_type):
                continue
            try:
                from_string(raw, cpp_type)
            except ConversionError:
                raise InputError(f"The port with name \"{name}\" and value \"{raw}\" can "
                                 f"not be converted to {cpp_type}", inst.node.location,
                                 hint="BehaviorTree.CPP refuses to create this tree") from None
