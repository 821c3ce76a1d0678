"""ReactiveFallback (BT.CPP src/controls/reactive_fallback.cpp): ReactiveSequence
(`btverify.compiler.controls.reactive_sequence`) with SUCCESS and FAILURE swapped: every
tick from child 0, FAILURE moves on, a SUCCESS halts the running later child and is
returned."""

from btverify.compiler.controls.reactive_sequence import ReactiveCompiler

REACTIVE_FALLBACK = ReactiveCompiler("FAILURE", "SUCCESS", "src/controls/reactive_fallback.cpp")
