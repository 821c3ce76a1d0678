"""ForceSuccess and ForceFailure (BT.CPP include/behaviortree_cpp/decorators/
force_success_node.h, force_failure_node.h): a completed child gives SUCCESS / FAILURE;
RUNNING and SKIPPED pass through."""

from btverify.compiler.decorators.mapping import MappingDecorator

FORCE_SUCCESS = MappingDecorator({"FAILURE": "SUCCESS"},
                                 "include/behaviortree_cpp/decorators/force_success_node.h")
FORCE_FAILURE = MappingDecorator({"SUCCESS": "FAILURE"},
                                 "include/behaviortree_cpp/decorators/force_failure_node.h")
