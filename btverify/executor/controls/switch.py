"""Switch2 .. Switch6 (BT.CPP include/behaviortree_cpp/controls/switch_node.h; ports
`variable`, `case_1` .. `case_N`; N+1 children, the last is the default).

Each tick: read `variable`; the first `case_i` that matches selects child i-1, else the
default child (also when `variable` cannot be read). A different child that was RUNNING
is halted first; then the selected child is ticked: RUNNING is remembered, SKIPPED is
returned (nothing remembered), a completed result resets all children. The node does
not set itself RUNNING before ticking the child. Matching is `btverify.convert.cases_match`
(`CheckStringEquality`). Halt forgets the running child.
"""

from __future__ import annotations

from btverify.convert import cases_match
from btverify.executor.errors import logic_error
from btverify.executor.node import ControlNode, PortError
from btverify.executor.status import Status


class Switch(ControlNode):
    """`cases` is N of SwitchN (set by the subclasses below)."""

    cases = 0

    def __init__(self, instance, context):
        super().__init__(instance, context)
        self.running_child = -1

    def tick(self) -> Status:
        if len(self.children) != self.cases + 1:
            raise logic_error("Wrong number of children in SwitchNode; "
                              "must be (num_cases + default)")
        selected = self.cases
        try:
            variable = self.get_input("variable")
        except PortError:
            variable = None
        if variable is not None:
            for index in range(self.cases):
                try:
                    case = self.get_input(f"case_{index + 1}")
                except PortError:
                    continue
                if cases_match(variable, case):
                    selected = index
                    break
        if self.running_child not in (-1, selected):
            self.halt_child(self.running_child)
        result = self.children[selected].execute_tick()
        if result is Status.SKIPPED:
            self.running_child = -1
        elif result is Status.RUNNING:
            self.running_child = selected
        else:
            self.reset_children()
            self.running_child = -1
        return result

    def halt(self) -> None:
        self.running_child = -1
        super().halt()


class Switch2(Switch):
    cases = 2


class Switch3(Switch):
    cases = 3


class Switch4(Switch):
    cases = 4


class Switch5(Switch):
    cases = 5


class Switch6(Switch):
    cases = 6
