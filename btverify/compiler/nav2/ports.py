"""Literal ports of Nav2 nodes, as the compiler needs them (a `{key}` is refused)."""

from __future__ import annotations

from btverify.errors import InputError
from btverify.instance import Instance

_TRUE = ("true", "True", "TRUE", "1")
_FALSE = ("false", "False", "FALSE", "0")


def literal_float(inst: Instance, port: str, default: float) -> float:
    text = inst.node.port(port)
    if text is None:
        return default
    try:
        return float(text.strip())
    except ValueError:
        raise InputError(f"{inst.id}: port {port}=\"{text}\" must be a number literal for "
                         "verification", inst.node.location,
                         hint="blackboard references in this port are not supported by the "
                              "compiler") from None


def literal_bool(inst: Instance, port: str, default: bool) -> bool:
    text = inst.node.port(port)
    if text is None:
        return default
    if text.strip() in _TRUE:
        return True
    if text.strip() in _FALSE:
        return False
    raise InputError(f"{inst.id}: port {port}=\"{text}\" must be true or false for "
                     "verification", inst.node.location)
