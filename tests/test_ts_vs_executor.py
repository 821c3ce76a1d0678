"""The compiled transition system and the reference executor agree tick by tick.

Hypothesis draws a tree over every builtin node (and, in the second test, the Nav2 pack
as well) and a spec (`tests/ts_strategies.py`),
then a path through the compiled system: at each tick, inputs chosen in the system's
order, each active input (guard true) taking a value in an order seeded by the draw,
backtracking where the input constraint fails; the next state is the concrete value of
every next-state expression (`ConcreteSystem`, independent of the engine's generated
code). The executor replays the same choices (sensor samples, leaf outcomes, values written)
through `btverify.leafmodels`, answering strictly: a choice the executor's leaf would
not allow is a disagreement. After every tick both must show the same status of every
node, the same events (ticked, started, halted while RUNNING, what it returned), the
same blackboard (every entry the system tracks: absent, empty, or its value) and the
same world. A value leaving the domain the spec gives it (an integer out of range, a
string a closed domain does not list) is a limit of the abstraction, not of BT.CPP: the
comparison ends in that tick, before anything else of it is compared. Otherwise a tick
in which the system's error flag rises must be one in which the executor raises, and
the other way round; the comparison ends there.
"""

from __future__ import annotations

import random
from pathlib import Path

import pytest
from hypothesis import HealthCheck, event, given, settings, strategies as st

from btverify.compiler import compile_tree
from btverify.compiler.variables import EVENT_KINDS, NodeEvent, NodeReturned
from btverify.compiler.domains import OTHER, domain_sort
from btverify.errors import InputError
from btverify.executor import Blackboard, Executor
from btverify.creation import creation_error
from btverify.executor.errors import CreationError
from btverify.executor.observer import EventObserver
from btverify.expand import expand
from btverify.ir.expr import BoolSort, EnumSort, Op, free_vars, postorder
from btverify.ir.system import default_value
from btverify.leafmodels import initial_world, model_leaves
from btverify.loader import load
from btverify.script.values import EMPTY
from btverify.spec.load import load as load_spec
from btverify.spec.model import LeafModel, Source
from btcpp_oracle import run_btcpp
from ts_strategies import HERE, Case, cases, document, environment

DATA = Path(__file__).parent / "data" / "engine"
TICKS = 10

_OPS = {
    Op.NOT: lambda a: not a, Op.AND: lambda *a: all(a), Op.OR: lambda *a: any(a),
    Op.EQ: lambda a, b: a == b, Op.LT: lambda a, b: a < b, Op.LE: lambda a, b: a <= b,
    Op.ADD: lambda a, b: a + b, Op.SUB: lambda a, b: a - b, Op.MUL: lambda a, b: a * b,
    Op.NEG: lambda a: -a, Op.ITE: lambda c, t, e: t if c else e,
}


def values_of(roots, assignment) -> dict[int, object]:
    """The value of every node under `roots` (by uid) when the variables are `assignment`."""
    values: dict[int, object] = {}
    for node in postorder(roots):
        if node.op is Op.CONST:
            values[node.uid] = node.value
        elif node.op is Op.VAR:
            values[node.uid] = assignment[node.value]
        else:
            values[node.uid] = _OPS[node.op](*(values[a.uid] for a in node.args))
    return values


class ConcreteSystem:
    """Concrete steps of a transition system: `initial()`, and `step(state, rng)`: one
    valid valuation of the inputs (guards decide which inputs are chosen, `rng` the order
    values are tried in) and the next state."""

    def __init__(self, system, constraints):
        self.system = system
        names = [i.name for i in system.inputs]
        position = {name: k for k, name in enumerate(names)}
        self.checks: list[list] = [[] for _ in names]
        self.state_checks = []
        for conjunct in constraints:
            read = [position[v.value] for v in free_vars(conjunct) if v.value in position]
            (self.checks[max(read)] if read else self.state_checks).append(conjunct)
        self.next = [system.next[v.name] for v in system.state_vars]

    def initial(self) -> dict:
        return {v.name: self.system.init[v.name].value for v in self.system.state_vars}

    def step(self, state: dict, rng) -> tuple[dict, dict, set[str]]:
        inputs = self.system.inputs
        assignment = dict(state)
        active: set[str] = set()

        def holds(exprs) -> bool:
            values = values_of(exprs, assignment)
            return all(values[e.uid] for e in exprs)

        def choose(k: int) -> bool:
            if k == len(inputs):
                return True
            var = inputs[k]
            if holds([var.guard]):
                active.add(var.name)
                candidates = list(var.sort.values())
                rng.shuffle(candidates)
            else:
                active.discard(var.name)
                candidates = [default_value(var.sort)]
            for value in candidates:
                assignment[var.name] = value
                if holds(self.checks[k]) and choose(k + 1):
                    return True
            del assignment[var.name]
            return False

        assert holds(self.state_checks) and choose(0), "no valid inputs in this state"
        values = values_of(self.next, assignment)
        after = {v.name: values[e.uid] for v, e in zip(self.system.state_vars, self.next)}
        return after, {i.name: assignment[i.name] for i in inputs}, active


class StrictOracle:
    """Answers the executor's leaves from the system's inputs of the current tick;
    an outcome the leaf does not allow, or one the system did not choose where the
    leaf has a choice, fails the test."""

    def __init__(self, comp, sensors: dict):
        self.comp = comp
        self.sensors = sensors
        self.choices: dict = {}
        self.used: dict[int, int] = {}

    def next_tick(self, choices: dict, sensors: dict) -> None:
        self.choices, self.sensors, self.used = choices, sensors, {}

    def sensor(self, name: str):
        return self.sensors[name]

    def outcome(self, instance, allowed):
        answers = self.choices["outcomes"].get(instance.uid, [])
        k = self.used.get(instance.uid, 0)
        self.used[instance.uid] = k + 1
        if k < len(answers):
            answer = answers[k]
            assert answer in allowed, \
                f"{instance.path}: the system chose {answer}, the executor allows {allowed}"
            return answer
        assert len(allowed) == 1, \
            f"{instance.path}: the system made no choice, the executor allows {allowed}"
        return allowed[0]

    def write(self, instance, port):
        key = f"{instance.uid}.{port}"
        values = self.choices["write_list"].get(key, [])
        k = self.used.get(key, 0)
        self.used[key] = k + 1
        assert k < len(values), f"{instance.path}: no value written to {port}"
        return values[k]


def same_value(sort, ts_value, actual) -> bool:
    if isinstance(sort, EnumSort):
        if ts_value == OTHER:
            return isinstance(actual, str) and actual not in sort.values_[:-1]
        return actual == ts_value
    if isinstance(actual, str) or actual is None:
        return False
    if isinstance(sort, BoolSort):
        return actual in (0, 1) and bool(actual) == ts_value
    return float(actual) == float(ts_value)


def executor_entry(executor: Executor, name: str):
    """(presence, value) of the entry behind the system's variable `bb.<...>`."""
    rest = name[len("bb."):]
    scope, _, key = rest.partition(".") if rest.split(".")[0].isdigit() else ("0", "", rest)
    entry = executor.blackboard(int(scope)).storage.get(key)
    if entry is None:
        return "absent", None
    if entry.value is EMPTY:
        return "empty", None
    return "set", entry.value


def _literal_refusal(tree, env) -> bool:
    """Whether the compiler refuses the tree as the factory does (a port literal BT.CPP
    cannot convert): those refusals are compared message for message below."""
    try:
        compile_tree(tree, env)
    except InputError as error:
        return "can not be converted" in error.message
    return False


def run_case(tree, env, picks, custom_ids=()) -> str:
    """Walk the system along `picks` and replay on the executor, comparing every tick.
    Returns how the comparison ended ("end", "error", "range", "create": both refuse
    a port literal BT.CPP cannot convert, with its message; "uncreatable": BT.CPP's
    factory refuses the tree, which `check` refuses before compiling it)."""
    if creation_error(tree, env) is not None and not _literal_refusal(tree, env):
        return "uncreatable"
    try:
        comp = compile_tree(tree, env)
    except InputError as error:
        if "can not be converted" not in error.message:
            raise
        with pytest.raises(CreationError) as refused:
            Executor(tree, model_leaves(env, initial_world(env), None, custom_ids))
        assert refused.value.message == error.message
        return "create"
    comp = comp.observing([NodeEvent(inst.uid, kind) for inst in tree.nodes
                           for kind in EVENT_KINDS]
                          + [NodeReturned(inst.uid) for inst in tree.nodes])
    system = comp.system
    concrete = ConcreteSystem(system, comp.context.constraints)
    runtime_sites = [e for e in comp.error_sites if e.kind == "runtime"]
    range_sites = [e for e in comp.error_sites if e.kind == "range"]

    world = initial_world(env)
    board = Blackboard()
    for key, value in env.blackboard.items():
        board.set(key, value)
    defaults = {name: domain_sort(f"sensor.{name}", s.domain).values()[0]
                for name, s in env.sensors.items()}
    oracle = StrictOracle(comp, defaults)
    executor = Executor(tree, model_leaves(env, world, oracle, custom_ids), blackboard=board)
    record_of = EventObserver(executor)

    state = concrete.initial()
    for tick, pick in enumerate(picks, start=1):
        before = state
        state, inputs, active = concrete.step(before, random.Random(pick))
        after = state
        where = {**before, **inputs}
        sites = runtime_sites + range_sites
        values = values_of([e.condition for e in sites], where)
        fired = [e for e in runtime_sites if values[e.condition.uid]]
        out_of_range = [e for e in range_sites if values[e.condition.uid]]
        chosen = {i.name: inputs[i.name] for i in system.inputs if i.name in active}
        choices = comp.choices(after, chosen)
        choices["write_list"] = {}
        for name, value in chosen.items():
            if name.startswith("write."):
                site = name[len("write."):].split("#")[0]
                choices["write_list"].setdefault(site, []).append(value)
        oracle.next_tick(choices, {name: inputs.get(f"sensor.{name}", defaults[name])
                                   for name in env.sensors})
        if tick > 1:
            executor.advance(env.tick_period_ms)
        record = executor.tick()
        if out_of_range:
            return "range"
        if record.error is not None or fired:
            assert record.error is not None, \
                f"tick {tick}: the system says {fired[0].message}, the executor ran on"
            assert fired, f"tick {tick}: the executor raised {record.error.message}, " \
                          "the system has no error"
            return "error"
        compare(tick, comp, tree, after, executor, record_of, world)
        record_of.clear()
    return "end"


def compare(tick, comp, tree, after, executor, events, world) -> None:
    view = comp.decode(after)
    for inst in tree.nodes:
        at = f"tick {tick}: {inst.path} (uid {inst.uid})"
        assert executor.status(inst.uid).name == view["status"][inst.uid], f"{at}: status"
        ev = view["events"][inst.uid]
        assert ev["ticked"] == (inst.uid in events.ticked), f"{at}: ticked"
        assert ev["started"] == (inst.uid in events.started), f"{at}: started"
        assert ev["halted"] == (inst.uid in events.halted), f"{at}: halted"
        assert ev["returned"] == events.returned.get(inst.uid, "NONE"), f"{at}: returned"
    for var in comp.system.state_vars:
        if var.name.startswith("bb."):
            presence = after.get("presence." + var.name[len("bb."):], "set")
            actual_presence, actual = executor_entry(executor, var.name)
            assert actual_presence == presence, f"tick {tick}: {var.name} is {presence} in " \
                                                f"the system, {actual_presence} on the executor"
            if presence == "set":
                assert same_value(var.sort, after[var.name], actual), \
                    f"tick {tick}: {var.name} = {after[var.name]!r}, executor {actual!r}"
        elif var.name.startswith("world."):
            actual = world[var.name[len("world."):]]
            assert same_value(var.sort, after[var.name], actual), \
                f"tick {tick}: {var.name} = {after[var.name]!r}, executor {actual!r}"


def build(case: Case, tmp_path: Path):
    path = tmp_path / "tree.xml"
    path.write_text(case.xml)
    return expand(load(str(path)))


@settings(max_examples=200, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture,
                                 HealthCheck.data_too_large])
@given(case=cases(), picks=st.lists(st.integers(0, 10_000), min_size=1, max_size=TICKS))
def test_random_trees_agree(case, picks, tmp_path):
    tree = build(case, tmp_path)
    event(run_case(tree, case.env, picks, case.custom_ids))


@settings(max_examples=120, deadline=None,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture,
                                 HealthCheck.data_too_large])
@given(case=cases(nav2=True), picks=st.lists(st.integers(0, 10_000), min_size=1,
                                              max_size=TICKS))
def test_random_trees_with_nav2_nodes_agree(case, picks, tmp_path):
    tree = build(case, tmp_path)
    event(run_case(tree, case.env, picks, case.custom_ids))


def test_copying_a_long_into_an_int_entry_is_a_type_error(tmp_path):
    """i0 holds an int from outside; the script writes u0 as a long; SetBlackboard copies
    it through the SubTree's remapping into i0: BT.CPP raises, the system must too."""
    path = tmp_path / "tree.xml"
    path.write_text(document(
        '<Sequence _onFailure="u0 := 0"><SubTree ID="Sub0" i0="{i0}" i1="{u0}"/></Sequence>',
        '<SetBlackboard output_key="i0" value="{i1}"/>'))
    tree = expand(load(str(path)))
    env = environment({})
    assert env.blackboard["i0"] == 0
    assert run_case(tree, env, [0, 1]) == "error"


def test_a_string_assigned_to_the_any_entry_set_blackboard_left_is_a_type_error(tmp_path):
    """SetBlackboard of a string into an untyped entry leaves a `BT::Any` entry without a
    value; a script then assigning a string to it throws in BT.CPP (no converter): the
    system must raise in the same tick."""
    path = tmp_path / "tree.xml"
    path.write_text(document(
        '<SetBlackboard output_key="s1" value="{s0}" _onSuccess="s1 := \'a\'"/>'))
    assert run_case(expand(load(str(path))), environment({}), [0]) == "error"


@pytest.mark.parametrize("main,ending", [
    ('<SubTree ID="Sub0"/>', "error"),
    ('<Sequence><Act out="{i0}"/><SubTree ID="Sub0" i0="{i0}"/></Sequence>', "end"),
])
def test_a_leaf_writing_an_entry_that_holds_no_value_is_a_run_time_error(
        tmp_path, main, ending):
    """Act's model writes `i0` to its port `out="{i0}"`. In the isolated `Sub0` the port
    declares a local `i0` that holds no value: reading it is the tick's run-time error
    for both (not an empty write); remapped to the root's initialised `i0`, the same
    write runs on."""
    path = tmp_path / "tree.xml"
    path.write_text(document(main, '<Act out="{i0}"/>'))
    writes_i0 = LeafModel("Act", "sync_action", HERE,
                          writes={"out": Source.expression("i0", HERE)})
    assert run_case(expand(load(str(path))), environment({"Act": writes_i0}),
                    [0, 1]) == ending


@pytest.mark.parametrize("writer", [
    '<GoalUpdater output_goals="{s0}"><AlwaysSuccess/></GoalUpdater>',
    '<ForceSuccess><Locate pose="{s0}"/></ForceSuccess>',
])
def test_a_write_through_a_typed_port_types_the_entry(tmp_path, writer):
    """`s0` holds the string 'a' from outside (untyped). Nav2's GoalUpdater writes its
    `output_goals` (`nav_msgs::msg::Goals`), a condition its `pose` port declared
    `geometry_msgs::msg::PoseStamped`: `setOutput` writes with the port's type, so the
    entry is of that type and SetBlackboard's string "a" cannot be converted to it. BT.CPP
    throws; the system must too (it wrote with the value's type, a string, and ran on)."""
    path = tmp_path / "tree.xml"
    path.write_text(
        '<root BTCPP_format="4" main_tree_to_execute="Main"><BehaviorTree ID="Main">'
        f'<Sequence>{writer}<SetBlackboard output_key="s0" value="a"/></Sequence>'
        '</BehaviorTree><TreeNodesModel><Condition ID="Locate">'
        '<output_port name="pose" type="geometry_msgs::msg::PoseStamped"/></Condition>'
        '</TreeNodesModel></root>')
    assert run_case(expand(load(str(path))), environment({}), [0], ("Locate",)) == "error"


@pytest.mark.parametrize("picks", [[0], [1, 2], [9999, 17, 4242]])
def test_a_typed_write_after_an_untyped_one_into_one_entry_agrees(tmp_path, picks):
    """Job's untyped `out` and GoalUpdater's `output_goal` (`geometry_msgs::msg::
    PoseStamped`) write the same entry: the type of a port that created no entry must
    still be one the entry's declared type can take (it was an input error)."""
    path = tmp_path / "tree.xml"
    path.write_text(document('<Sequence><Job out="{s0}"/><GoalUpdater output_goal="{s0}">'
                             '<AlwaysSuccess/></GoalUpdater></Sequence>'))
    assert run_case(expand(load(str(path))), environment({}), picks, ("Job",)) in (
        "end", "error")


@pytest.mark.parametrize("picks", [[0, 0, 0], [1, 2, 3], [9999, 17, 4242]])
def test_a_string_the_tree_writes_is_not_matched_as_an_unknown_string(tmp_path, picks):
    """`s0` (open domain a, b, c) starts as 'a'; the Switch's default branch writes 'd',
    which no case matches ('b', and "1" three times). BT.CPP fails every tick; the
    system must not let `d`, read back, match case "1" as an unlisted string could."""
    path = tmp_path / "tree.xml"
    path.write_text(document(
        '<Switch6 name="n1" variable="{s0}" case_3="b" case_4="1" case_5="1" case_6="1">'
        + '<AlwaysSuccess/>' * 6
        + '<Inverter><Script code="s0 := \'d\'"/></Inverter></Switch6>'))
    assert run_case(expand(load(str(path))), environment({}), picks) == "end"


def _fixed_cases():
    yield DATA / "reactive_goto.xml", DATA / "reactive_goto.toml"
    yield DATA / "patrol_n3_k2.xml", DATA / "patrol_k2.toml"


@pytest.mark.parametrize("tree_path,spec_path", list(_fixed_cases()),
                         ids=lambda p: Path(p).stem)
@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(picks=st.lists(st.integers(0, 1000), min_size=1, max_size=12))
def test_engine_trees_agree(tree_path, spec_path, picks):
    tree = expand(load(str(tree_path)))
    run_case(tree, load_spec(str(spec_path)), picks)


@pytest.mark.parametrize("picks", [[0, 0, 0], [1, 2, 3], [9999, 17, 4242]])
def test_a_loop_first_ticked_after_a_precondition_holds_no_queue(tmp_path, picks):
    """The LoopInt's `_successIf` holds while it is IDLE: it returns SUCCESS without
    `tick()`, so it never copied its static queue. WhileDoElse ticks its condition again
    in the next tick without resetting it: not IDLE, the node does not copy the queue
    now either, pops nothing and returns `if_empty` (BT.CPP's `current_queue_` is
    still null). The system popped the first item (found by the check-level campaign,
    `tests/campaign/regressions/loop_first_ticked_after_a_precondition_holds_no_queue.json`)."""
    path = tmp_path / "tree.xml"
    path.write_text(document(
        '<WhileDoElse><LoopInt queue="3" value="{i0}" if_empty="FAILURE" _successIf="true">'
        '<AlwaysSuccess/></LoopInt><Sleep msec="1000"/><AlwaysSuccess/></WhileDoElse>'))
    assert run_case(expand(load(str(path))), environment({}), picks) == "end"


@pytest.mark.parametrize("parent", ["Sequence", "SequenceWithMemory", "Fallback",
                                    "ReactiveSequence", "ReactiveFallback"])
def test_a_control_a_precondition_completed_keeps_its_skip_memory(tmp_path, parent):
    """The control's `_successIf` holds while it is IDLE: SUCCESS without `tick()`.
    WhileDoElse ticks it again in the next tick without resetting it, so it does not
    start a new activation: its memory of skipped children is the constructor's
    (BT.CPP's Sequence and Fallback start with `all_skipped_` true), its only child is
    skipped, it returns SKIPPED, and WhileDoElse then sets itself IDLE, which BT.CPP
    refuses. The system had Sequence and Fallback return SUCCESS (their flag started
    false) and ran on."""
    body = (f'<WhileDoElse><{parent} _successIf="true"><AlwaysSuccess _skipIf="true"/>'
            f'</{parent}><Sleep msec="1000"/><AlwaysFailure/></WhileDoElse>')
    engine = run_btcpp(f'<root BTCPP_format="4" main_tree_to_execute="Main"><BehaviorTree '
                       f'ID="Main">{body}</BehaviorTree></root>', {}, 2)
    assert engine.steps[0].root == "RUNNING" and "IDLE" in engine.steps[1].error
    path = tmp_path / "tree.xml"
    path.write_text(document(body))
    assert run_case(expand(load(str(path))), environment({}), [0, 1]) == "error"
