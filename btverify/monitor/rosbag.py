"""Reading Nav2's `behavior_tree_log` topic from a rosbag2 (MCAP or SQLite 3).

Nav2's `RosTopicLogger` (nav2_behavior_tree/include/nav2_behavior_tree/
ros_topic_logger.hpp) publishes, after each tick in which some status changed, one
`nav2_msgs/msg/BehaviorTreeLog`: its `event_log` lists the tick's changes, each with a
timestamp, the node's name, its uid, and the previous and current status as text. One message is one tick.
The bag is read with `rosbags` (the optional extra `btverify[rosbag]`), with the message
definition the bag stores, else Nav2's current one. Nav2 before Jazzy has no `uid`
field: its changes are matched to nodes by name.
"""

from __future__ import annotations

from btverify.document import Location
from btverify.errors import InputError
from btverify.monitor.recording import STATUSES, Change, Recording

TOPIC = "/behavior_tree_log"
MSGTYPE = "nav2_msgs/msg/BehaviorTreeLog"
DEFINITIONS = {
    "nav2_msgs/msg/BehaviorTreeStatusChange":
        "builtin_interfaces/Time timestamp\nstring node_name\nuint16 uid\n"
        "string previous_status\nstring current_status\n",
    MSGTYPE: "builtin_interfaces/Time timestamp\n"
             "nav2_msgs/BehaviorTreeStatusChange[] event_log\n",
}


def typestore(stored: str | None = None):
    """A ROS 2 type store that knows Nav2's log messages: as `stored` (the definition of
    BehaviorTreeLog a bag holds, with its dependencies) defines them, else Nav2's."""
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    types = {}
    if stored:
        types.update(get_types_from_msg(stored, MSGTYPE))
    else:
        for name, text in DEFINITIONS.items():
            types.update(get_types_from_msg(text, name))
    store.register(types)
    return store


def read_rosbag(path: str, topic: str = TOPIC) -> Recording:
    try:
        from rosbags.rosbag2 import Reader
        from rosbags.rosbag2.errors import ReaderError
    except ImportError:
        raise InputError("reading a rosbag2 needs the rosbags library",
                         hint="pip install 'btverify[rosbag]'") from None
    where = Location(path, 1)
    bursts = []
    try:
        with Reader(path) as reader:
            connections = [c for c in reader.connections if c.topic == topic]
            if not connections:
                topics = ", ".join(sorted({c.topic for c in reader.connections})) or "none"
                raise InputError(f"the bag has no topic {topic}", where,
                                 hint=f"topics: {topics}; choose one with --topic")
            stores = {}
            for connection in connections:
                if connection.msgtype != MSGTYPE:
                    raise InputError(f"{topic} carries {connection.msgtype}, not {MSGTYPE}",
                                     where)
                definition = getattr(connection.msgdef, "data", None)
                stores[connection.id] = typestore(definition)
            for connection, _, raw in reader.messages(connections=connections):
                message = stores[connection.id].deserialize_cdr(raw, MSGTYPE)
                bursts.append(tuple(_change(event, where) for event in message.event_log))
    except (ReaderError, OSError) as error:
        raise InputError(f"cannot read the rosbag2 {path}: {error}", where,
                         hint="give the bag's directory (with metadata.yaml) or its "
                              ".mcap / .db3 file") from None
    return Recording(path, "rosbag2", tuple(bursts), grouped=True)


def _change(event, where: Location) -> Change:
    status = event.current_status.strip()
    if status not in STATUSES:
        raise InputError(f"status {status!r} of {event.node_name} is not a BT::NodeStatus",
                         where)
    time_us = event.timestamp.sec * 1_000_000 + event.timestamp.nanosec // 1000
    return Change(time_us, int(getattr(event, "uid", 0)), status, event.node_name)
