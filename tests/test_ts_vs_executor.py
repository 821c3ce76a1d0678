"""The compiled transition system and the reference executor agree tick by tick.

Hypothesis draws a path through the compiled system (which successor to take at each
tick); the executor then replays the same choices (sensor samples, leaf outcomes)
through `btverify.leafmodels`, and after every tick both must show the same status for
every node and the same world variables.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings, strategies as st

from btverify.compiler import compile_tree
from btverify.executor.executor import Executor
from btverify.expand import expand
from btverify.ir.codegen import compile_system
from btverify.leafmodels import ScriptedOracle, initial_world, model_leaves
from btverify.loader import load
from btverify.spec.load import load as load_spec

DATA = Path(__file__).parent / "data" / "engine"


def _cases():
    yield DATA / "reactive_goto.xml", DATA / "reactive_goto.toml"
    yield DATA / "patrol_n3_k2.xml", DATA / "patrol_k2.toml"


@pytest.fixture(scope="module")
def compiled():
    out = []
    for tree_path, spec_path in _cases():
        tree = expand(load(str(tree_path)))
        env = load_spec(str(spec_path))
        comp = compile_tree(tree, env)
        out.append((tree, env, comp, compile_system(comp.system, with_inputs=True)))
    return out


def _walk(code, picks):
    """A path of the compiled system: at each tick the successor `pick % count`."""
    state = code.initial_states()[0]
    steps = []
    for pick in picks:
        succ = list(code.successors(state, code.limits))
        state, _bits, codes, active = succ[pick % len(succ)]
        steps.append((code.decode_inputs(codes, active), code.decode_state(state)))
    return steps


@settings(max_examples=60, deadline=None)
@given(case=st.integers(0, 1), picks=st.lists(st.integers(0, 1000), min_size=1, max_size=12))
def test_statuses_and_world_agree(compiled, case, picks):
    tree, env, comp, code = compiled[case]
    steps = _walk(code, picks)
    world = initial_world(env)
    defaults = {name: False for name in env.sensors}
    oracle = ScriptedOracle([comp.choices(state, inputs) for inputs, state in steps], defaults)
    executor = Executor(tree, model_leaves(env, world, oracle))
    for tick, (inputs, state) in enumerate(steps):
        oracle.next_tick()
        executor.tick()
        view = comp.decode(state)
        for inst in tree.nodes:
            assert executor.status(inst.uid).name == view["status"][inst.uid], \
                f"tick {tick + 1}: status of {inst.path}"
        assert world == view["world"], f"tick {tick + 1}: world"
        executor.advance(env.tick_period_ms)
