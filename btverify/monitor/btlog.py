"""Reading BehaviorTree.CPP's FileLogger2 `.btlog` (what Groot2 replays).

The format, as `src/loggers/bt_file_logger_v2.cpp` writes it: the text
`BTCPP4-FileLogger2`, one protocol byte (1), a little-endian int32 N and N bytes of the
tree's XML (`WriteTreeToXML` with `_uid` attributes), an int64 timestamp in
microseconds since the epoch, then 9-byte transitions: 6 bytes of microseconds since
that timestamp, a uint16 node uid, a uint8 status (0 IDLE, 1 RUNNING, 2 SUCCESS,
3 FAILURE, 4 SKIPPED), all little-endian.
"""

from __future__ import annotations

from btverify.document import Location
from btverify.errors import InputError
from btverify.monitor.recording import STATUSES, Change, Recording
from btverify.userfile import read_bytes

MAGIC = b"BTCPP4-FileLogger2"
MAX_BYTES = 256 * 1024 * 1024
_TRANSITION = 9


def read_btlog(path: str) -> Recording:
    data = read_bytes(path, "FileLogger2 log", MAX_BYTES)
    where = Location(path, 1)
    if not data.startswith(MAGIC):
        raise InputError("not a BehaviorTree.CPP FileLogger2 log (no BTCPP4-FileLogger2 "
                         "header)", where, hint="record it with BT::FileLogger2 (.btlog)")
    offset = len(MAGIC)
    if len(data) < offset + 5 or data[offset] != 1:
        raise InputError("unsupported FileLogger2 protocol (this btverify reads protocol 1)",
                         where)
    size = int.from_bytes(data[offset + 1:offset + 5], "little", signed=True)
    start = offset + 5
    if size < 0 or start + size + 8 > len(data):
        raise InputError("truncated FileLogger2 log: the tree's XML or the first timestamp "
                         "is cut off", where)
    xml = data[start:start + size]
    body = data[start + size + 8:]
    whole = len(body) - len(body) % _TRANSITION
    changes = []
    for k in range(0, whole, _TRANSITION):
        record = body[k:k + _TRANSITION]
        status = record[8]
        if status >= len(STATUSES):
            raise InputError(f"transition {k // _TRANSITION + 1} has status code {status}, "
                             "which is not a BT::NodeStatus", where)
        changes.append(Change(int.from_bytes(record[:6], "little"),
                              int.from_bytes(record[6:8], "little"), STATUSES[status]))
    return Recording(path, "btlog", (tuple(changes),), tree_xml=xml)
