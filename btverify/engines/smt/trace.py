"""A Z3 model of an unrolling as a run of the slice (`engines.rebuild.SliceMove`s)."""

from __future__ import annotations

import z3

from btverify.engines.rebuild import SliceMove
from btverify.engines.smt.symbolic import Frames


def slice_run(frames: Frames, model: z3.ModelRef, depth: int
              ) -> tuple[dict, list[SliceMove]]:
    """The slice's state at step 0 and its moves up to step `depth`."""
    sym = frames.sym
    kept = sym.cut.system
    encoding = sym.encoding

    def values(terms: dict, variables) -> dict:
        return {v.name: encoding.value(model.eval(terms[v.name], model_completion=True),
                                       v.sort) for v in variables}

    start = values(frames.state(0), kept.state_vars)
    moves = [SliceMove(values(frames.inputs(k), kept.inputs),
                       values(frames.state(k + 1), kept.state_vars))
             for k in range(depth)]
    return start, moves
