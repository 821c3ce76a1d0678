"""KeepRunningUntilFailure (BT.CPP include/behaviortree_cpp/decorators/
keep_running_until_failure_node.h): child SUCCESS -> RUNNING (child reset); FAILURE ->
FAILURE; RUNNING -> RUNNING; SKIPPED -> RUNNING."""

from btverify.compiler.decorators.mapping import MappingDecorator

KEEP_RUNNING_UNTIL_FAILURE = MappingDecorator(
    {"SUCCESS": "RUNNING", "SKIPPED": "RUNNING"},
    "include/behaviortree_cpp/decorators/keep_running_until_failure_node.h")
