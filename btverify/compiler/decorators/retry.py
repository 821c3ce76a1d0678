"""RetryUntilSuccessful (BT.CPP src/decorators/retry_node.cpp; port `num_attempts`, -1 =
forever): Repeat (`btverify.compiler.decorators.repeat`) with the roles of SUCCESS and
FAILURE swapped: FAILURE counts an attempt, SUCCESS ends it."""

from btverify.compiler.decorators.repeat import LoopingDecorator

RETRY = LoopingDecorator("num_attempts", "FAILURE", "src/decorators/retry_node.cpp")
