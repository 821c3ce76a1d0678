"""Fallback and AsyncFallback (BT.CPP src/controls/fallback_node.cpp).

The mirror image of Sequence: FAILURE or SKIPPED moves on, SUCCESS resets everything
and returns SUCCESS, after the last child FAILURE (SKIPPED if all were skipped);
AsyncFallback yields after a synchronous FAILURE.
"""

from btverify.compiler.controls.sequence import SequenceCompiler

FALLBACK = SequenceCompiler(asynchronous=False, moves_on="FAILURE", stops_on="SUCCESS")
FALLBACK.source = "src/controls/fallback_node.cpp"
ASYNC_FALLBACK = SequenceCompiler(asynchronous=True, moves_on="FAILURE", stops_on="SUCCESS")
ASYNC_FALLBACK.source = "src/controls/fallback_node.cpp"
