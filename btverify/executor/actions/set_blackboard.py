"""SetBlackboard (BT.CPP include/behaviortree_cpp/actions/set_blackboard_node.h; ports
`output_key`, `value`).

Writes `value` into the entry named by `output_key`, SUCCESS. A literal is written as a
string (a new entry becomes a `std::string` entry; into an existing entry of another
declared type it is converted with that type's `convertFromString`). `value="{src}"`
copies the source entry's value (and, for a new destination, its declared type); a
missing source throws; a source without a value gives FAILURE.
"""

from __future__ import annotations

from btverify.executor.builtin_leaf import BuiltinSyncAction
from btverify.executor.errors import logic_error, runtime_error
from btverify.executor.node import PortError, blackboard_key
from btverify.executor.status import Status
from btverify.executor.types import STRING_TYPE, ConversionError, from_string
from btverify.script.values import EMPTY


class SetBlackboard(BuiltinSyncAction):
    def tick(self) -> Status:
        try:
            output_key = self.get_input("output_key", STRING_TYPE)
        except PortError:
            raise runtime_error("missing port [output_key]") from None
        raw_value = self.ports.get("value", "")
        destination = self.blackboard.get_entry(output_key)
        source_key = blackboard_key("value", raw_value)
        if source_key is not None:
            source = self.blackboard.get_entry(source_key)
            if source is None:
                raise runtime_error("Can't find the port referred by [value]")
            if destination is None:
                destination = self.blackboard.create_entry(output_key, source.type)
            value, value_type = source.value, source.value_type
        else:
            value, value_type = raw_value, STRING_TYPE
        if value is EMPTY:
            return Status.FAILURE
        if (destination is not None and destination.type not in (None, STRING_TYPE)
                and isinstance(value, str)):
            try:
                value = from_string(value, destination.type)
            except ConversionError as error:
                raise logic_error(f"Can't convert string [{value}] to type "
                                  f"[{destination.type}]: {error}") from None
            value_type = destination.type
        self.blackboard.set(output_key, value, value_type)
        return Status.SUCCESS
