"""Groot2 logs: a counterexample as a `.btlog` of BehaviorTree.CPP's FileLogger2.

The format follows `src/loggers/bt_file_logger_v2.cpp` and `WriteTreeToXML`
(`src/xml_parsing.cpp`) of BehaviorTree.CPP 4.8.2:

- the 18 bytes `BTCPP4-FileLogger2`, then the protocol byte 1;
- the length of the tree XML (int32, little-endian), then the XML: `<root
  BTCPP_format="4">`, one `<BehaviorTree ID _fullpath>` per tree instance (the main tree
  first, then each SubTree instance in uid order), every node with its `name`, `_uid`
  and ports (a SubTree as `<SubTree ID _fullpath _uid/>`, its content in its own
  `<BehaviorTree>`), then `<TreeNodesModel>` with one `<Kind ID/>` per registration ID;
- the first timestamp (int64 microseconds, little-endian; here 0: the trace's virtual
  time starts at 0);
- 9 bytes per status change: 6 bytes of microseconds since the first timestamp, 2 bytes
  of node uid, 1 byte of `NodeStatus` (IDLE 0, RUNNING 1, SUCCESS 2, FAILURE 3, SKIPPED
  4), all little-endian.

The status changes are those of the reference executor replaying the trace (every
change, including back to IDLE, as FileLogger2 logs with `enableTransitionToIdle`),
stamped with the virtual time of their tick.
"""

from __future__ import annotations

import struct
import tempfile
from dataclasses import dataclass

from lxml import etree

from btverify.executor import StatusChange
from btverify.outputfile import write_output
from btverify.trace.model import InstanceRef, Trace
from btverify.trace.replay import loaded_from_copies, records

MAGIC = b"BTCPP4-FileLogger2"
PROTOCOL = 1
STATUS_CODES = {"IDLE": 0, "RUNNING": 1, "SUCCESS": 2, "FAILURE": 3, "SKIPPED": 4}
MAX_USEC = (1 << 48) - 1


@dataclass(frozen=True)
class Transition:
    usec: int
    uid: int
    status: str


@dataclass(frozen=True)
class BtLog:
    xml: str
    first_usec: int
    transitions: tuple[Transition, ...]


def tree_xml(trace: Trace) -> str:
    """The tree as `WriteTreeToXML(tree, add_metadata=true, add_builtin_models=true)`."""
    root = etree.Element("root", BTCPP_format="4")
    children: dict[int, list[InstanceRef]] = {}
    for instance in trace.instances:
        children.setdefault(instance.parent, []).append(instance)

    def add(instance: InstanceRef, parent) -> None:
        if instance.kind == "SubTree":
            element = etree.SubElement(parent, "SubTree", ID=instance.id,
                                       _fullpath=instance.path)
        else:
            element = etree.SubElement(parent, instance.id, name=instance.name or instance.id)
        element.set("_uid", str(instance.uid))
        for name, value in instance.ports:
            element.set(name, value)
        if instance.kind != "SubTree":
            for child in children.get(instance.uid, ()):
                add(child, element)

    tops = [(trace.main_tree, "", children.get(0, []))]
    tops += [(i.id, i.path, children.get(i.uid, [])) for i in trace.instances
             if i.kind == "SubTree"]
    for tree_id, path, roots in tops:
        tree = etree.SubElement(root, "BehaviorTree", ID=tree_id, _fullpath=path)
        for instance in roots:
            add(instance, tree)
    models = etree.SubElement(root, "TreeNodesModel")
    for registration, kind in sorted({(i.id, i.kind) for i in trace.instances}):
        etree.SubElement(models, kind, ID=registration)
    return etree.tostring(root, encoding="unicode")


def transitions(trace: Trace, tree, env) -> tuple[Transition, ...]:
    """Every status change of the executor replaying `trace`, with its tick's time."""
    found = []
    for now_ms, record in records(trace, tree, env):
        usec = min(int(round(now_ms * 1000)), MAX_USEC)
        for event in (*record.events_before, *record.events):
            if isinstance(event, StatusChange):
                found.append(Transition(usec, event.uid, event.new.name))
    return tuple(found)


def encode(xml: str, changes: tuple[Transition, ...], first_usec: int = 0) -> bytes:
    text = xml.encode("utf-8")
    parts = [MAGIC, bytes([PROTOCOL]), struct.pack("<i", len(text)), text,
             struct.pack("<q", first_usec)]
    for change in changes:
        parts.append(struct.pack("<Q", change.usec)[:6] + struct.pack("<H", change.uid)
                     + bytes([STATUS_CODES[change.status]]))
    return b"".join(parts)


def btlog(trace: Trace, tree, env) -> bytes:
    """The `.btlog` of `trace` replayed on `tree` with spec `env`."""
    return encode(tree_xml(trace), transitions(trace, tree, env))


def decode(data: bytes) -> BtLog:
    """Read a `.btlog` (ValueError when it is not one)."""
    if not data.startswith(MAGIC) or data[len(MAGIC):len(MAGIC) + 1] != bytes([PROTOCOL]):
        raise ValueError("not a FileLogger2 log of protocol 1")
    offset = len(MAGIC) + 1
    (size,) = struct.unpack_from("<i", data, offset)
    offset += 4
    xml = data[offset:offset + size].decode("utf-8")
    offset += size
    (first,) = struct.unpack_from("<q", data, offset)
    offset += 8
    if (len(data) - offset) % 9:
        raise ValueError("the transitions are not a whole number of 9-byte records")
    names = {code: name for name, code in STATUS_CODES.items()}
    found = []
    for start in range(offset, len(data), 9):
        usec = int.from_bytes(data[start:start + 6], "little")
        (uid,) = struct.unpack_from("<H", data, start + 6)
        found.append(Transition(usec, uid, names[data[start + 8]]))
    return BtLog(xml, first, tuple(found))


def is_btlog(path: str) -> bool:
    try:
        with open(path, "rb") as handle:
            return handle.read(len(MAGIC)) == MAGIC
    except OSError:
        return False


def write_btlog(trace: Trace, path: str) -> None:
    """Write the `.btlog` of `trace` (replayed on its recorded copies) to `path`,
    replacing only a previous log, atomically (`btverify.outputfile`)."""
    with tempfile.TemporaryDirectory(prefix="btverify-btlog-") as directory:
        tree, env = loaded_from_copies(trace, directory)
        data = btlog(trace, tree, env)
    write_output(path, data, is_btlog, "Groot2 log",
                 hint="choose another file name, or move this file away")
