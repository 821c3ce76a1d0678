"""The readings of the robot that some Nav2 decorators take (distance travelled since a
start pose, the time since the speed-adapted period started, a goal that changed on the
blackboard, a new path longer than the old one near the goal): none is a quantity the
tree computes, so each is a yes/no question that the runtime's oracle answers, every
tick anew (`oracle.outcome(instance, [False, True])`, in the order the compiler creates
its `choice.<uid>` inputs, `btverify.compiler.nav2.readings`)."""

from __future__ import annotations

from btverify.executor.errors import runtime_error
from btverify.executor.node import DecoratorNode, TreeNode
from btverify.executor.status import Status

ANSWERS = [False, True]


def reading(node: TreeNode, question: str) -> bool:
    """The oracle's answer to `question` for `node` in this tick."""
    oracle = node.runtime.oracle
    if oracle is None:
        raise runtime_error(f"{node.name}: nothing answers the robot reading "
                            f"\"{question}\" (run the tree with an oracle)")
    return bool(oracle.outcome(node.instance, ANSWERS))


class ReadingGate(DecoratorNode):
    """A decorator that ticks its child when it starts from IDLE, while the child is
    RUNNING, and when the reading `question` says yes (asked only when it decides);
    otherwise it returns RUNNING without ticking the child (GoalUpdatedController,
    SpeedController). Halt: DecoratorNode::halt."""

    question = ""

    def tick(self) -> Status:
        starting = self.status is Status.IDLE
        self.set_status(Status.RUNNING)
        if starting or self.child.status is Status.RUNNING or reading(self, self.question):
            return self.child.execute_tick()
        return self.status

    def halt(self) -> None:
        """DecoratorNode::halt: the child is halted."""
        super().halt()
