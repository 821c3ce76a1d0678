"""SetBlackboard (BT.CPP include/behaviortree_cpp/actions/set_blackboard_node.h; ports
`output_key`, `value`).

Writes `value` into the entry named by `output_key` with `Blackboard::set<BT::Any>`
(`Blackboard.set_any`), SUCCESS. A literal is a string; `value="{src}"` copies the
source entry's value (a new destination is first created with the source's type); a
missing source throws; a source without a value gives FAILURE. A string written into an
existing entry that is not a string entry goes through that entry's `parseString`
first: converted for a typed entry, no value at all for an `AnyTypeAllowed` entry (a
string written from outside or by a script), an error for a `BT::Any` entry.
"""

from __future__ import annotations

from btverify.executor.builtin_leaf import BuiltinSyncAction
from btverify.executor.errors import logic_error, runtime_error
from btverify.executor.node import PortError
from btverify.executor.status import Status
from btverify.executor.types import STRING_TYPE, ConversionError, parse_string
from btverify.pointer import remapped_key
from btverify.script.values import EMPTY


class SetBlackboard(BuiltinSyncAction):
    def tick(self) -> Status:
        try:
            output_key = self.get_input("output_key", STRING_TYPE)
        except PortError:
            raise runtime_error("missing port [output_key]") from None
        raw_value = self.ports.get("value", "")
        destination = self.blackboard.get_entry(output_key)
        source_key = remapped_key("value", raw_value)
        if source_key is not None:
            source = self.blackboard.get_entry(source_key)
            if source is None:
                raise runtime_error("Can't find the port referred by [value]")
            if destination is None:
                destination = self.blackboard.create_entry(output_key, source.declared)
            value, value_type = source.value, source.cpp_type
        else:
            value, value_type = raw_value, STRING_TYPE
        if value is EMPTY:
            return Status.FAILURE
        if (destination is not None and destination.declared != STRING_TYPE
                and isinstance(value, str)):
            try:
                value, value_type = parse_string(destination.declared, value)
            except ConversionError as error:
                shown = destination.declared or "BT::AnyTypeAllowed"
                raise logic_error(f"Can't convert string [{value}] to type [{shown}]: "
                                  f"{error}") from None
        self.blackboard.set_any(output_key, value, value_type)
        return Status.SUCCESS
