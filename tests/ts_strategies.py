"""Hypothesis strategies for random BT.CPP 4.8 trees over every builtin node, with a
spec (`Environment`) of leaf models, sensors and world variables to run them in.

`cases()` draws a `Case`: the XML text of a document (a main tree, up to two subtrees
instantiated with `{key}` / `{=}` remapping, literal remapping and `_autoremap`), the
environment, and the custom node IDs. The trees use

* controls: Sequence, Fallback, ReactiveSequence, ReactiveFallback, AsyncSequence,
  AsyncFallback, SequenceWithMemory, Parallel (thresholds from -3 to 3, some out of
  reach), ParallelAll, IfThenElse, WhileDoElse, Switch2..Switch6;
* decorators: Inverter, ForceSuccess, ForceFailure, KeepRunningUntilFailure, Repeat,
  RetryUntilSuccessful, RunOnce, Precondition, Delay, Timeout, LoopInt, LoopBool,
  LoopDouble, LoopString, SkipUnlessUpdated, WaitValueUpdate, SubTree;
* leaves: AlwaysSuccess, AlwaysFailure, Script, ScriptCondition, SetBlackboard,
  UnsetBlackboard, WasEntryUpdated, Sleep (multiples of the tick period), and three
  custom IDs (condition, sync action, async action) with random models: guarded
  outcomes over sensors, the blackboard and the world, durations, effects on world
  variables, writes to an output port (an expression, or any value);
* pre/post-condition attributes on any node;
* with `cases(nav2=True)`, also the Nav2 pack (`btverify.nodes.nav2`): PipelineSequence,
  RecoveryNode, RoundRobin, NonblockingSequence, PauseResumeController, PersistentSequence (its index
  in an integer entry or a literal), RateController, SingleTrigger, the
  decorators that take readings of the robot (DistanceController, SpeedController,
  GoalUpdatedController, PathLongerOnApproach) and GoalUpdater (writing its goals to
  integer and string entries), drawn as often as all builtins together.

The scripts stay in the fragment where the verifier's typed abstraction and BT.CPP's
dynamic types agree (DESIGN.md): integer entries hold integers, booleans come from
comparisons and `true`/`false`, strings are compared and assigned as strings; on top,
`MIXED_CONDITIONS` mix types as the engine allows, SetBlackboard writes numeric text
into integer entries, and port literals (`PORT_INTEGERS`, Parallel thresholds below
-children, Switch cases such as " 1" and "1.0", Loop items such as "2x") are read as
BT.CPP reads them. Entries that an UnsetBlackboard removes are
never watched (the compiler refuses that combination, `btverify.compiler.entries`).
Integer entries hold ints from outside (`INITIAL`) and longs or doubles written by
scripts, and SetBlackboard and SubTrees copy between them: the compiler models the
C++ type of every entry (`btverify.compiler.entries`), so the type errors BT.CPP raises
there are drawn and compared like any other.
"""

from __future__ import annotations

from dataclasses import dataclass

from hypothesis import strategies as st

from btverify.document import Location
from btverify.spec.model import (
    BoolDomain, Duration, EnumDomain, Environment, IntDomain, LeafModel, Outcome, Sensor,
    Source, WorldVariable,
)

TICK_MS = 100
HERE = Location("<generated spec>", 1, 1)

INT_KEYS = ("i0", "i1")
BOOL_KEYS = ("b0",)
STRING_KEYS = ("s0", "s1")
REMOVABLE_KEYS = ("u0", "s1")      # UnsetBlackboard targets: never watched
WATCHED_KEYS = ("i0", "i1", "b0", "s0")
STRINGS = ("a", "b", "c")
STORED_STRINGS = STRINGS + ("d",)
CASES = ("1", " 1", "1.0", "01", "1e0", "-0", "0")
"""Switch cases and literal `mode` remappings that match as numbers (CheckStringEquality)."""
"""Strings the trees compare with are listed in the domains; "d" is only stored (it is
`<other>`): comparing `<other>` with a listed string is decided, with an unlisted one
it is an input of the system, which the executor could not replay."""
DOMAINS = {"i0": IntDomain(0, 9), "i1": IntDomain(0, 9), "u0": IntDomain(0, 9),
           "d0": IntDomain(-3, 3), "b0": BoolDomain(), "s0": EnumDomain(STRINGS),
           "s1": EnumDomain(STRINGS), "mode": EnumDomain(STRINGS)}
INITIAL = {"i0": 0, "b0": False, "s0": "a", "mode": "a"}
"""`i1`, `u0`, `d0`, `s1` start without a value (absent, or empty when a port names
them); `mode` is only read, and SubTrees may remap it to a literal."""

SENSORS = {"f": BoolDomain(), "n": IntDomain(0, 2)}
WORLD = {"w": (IntDomain(0, 3), 0), "moving": (BoolDomain(), False)}
CUSTOM = {"Check": "condition", "Act": "sync_action", "Job": "async_action"}


@dataclass(frozen=True)
class Case:
    xml: str
    env: Environment
    custom_ids: tuple[str, ...]


# ---------------------------------------------------------------- expressions

MIXED_CONDITIONS = ("mode == 1", "mode != 0", "mode < 'b'", "mode >= 'a'", "mode == true",
                    "mode", "!mode", "i0", "i0 ? true : false", "i0 + 1")
"""Conditions BT.CPP evaluates by dynamic type: a string compared with a number or a
bool, strings ordered, a string or an integer as a condition (run-time errors).
Only `mode` (never `<other>`: it is read, or remapped to a literal) is a string here,
so that no comparison depends on a string the abstraction lost."""

PORT_INTEGERS = ("-2", "-0", "1_0", "3abc", "0x3", "1e1", "2.0", " 3", "+3")
"""Integer port literals as BT.CPP reads them (`std::from_chars`; the last two make it
refuse the tree)."""

int_atoms = st.one_of(st.sampled_from(INT_KEYS + ("u0",)), st.integers(0, 3).map(str))


@st.composite
def conditions(draw, depth: int = 0):
    """A boolean script expression (BT.CPP syntax)."""
    kind = draw(st.sampled_from(["cmp", "cmp", "bool", "string", "const", "mixed"]
                                + (["and", "or", "not"] if depth < 2 else [])))
    if kind == "cmp":
        op = draw(st.sampled_from(["<", ">", "==", "!=", "<=", ">="]))
        return f"{draw(int_atoms)} {op} {draw(int_atoms)}"
    if kind == "bool":
        return draw(st.sampled_from(BOOL_KEYS))
    if kind == "string":
        key = draw(st.sampled_from(STRING_KEYS + ("mode",)))
        return f"{key} {draw(st.sampled_from(['==', '!=']))} '{draw(st.sampled_from(STRINGS))}'"
    if kind == "const":
        return draw(st.sampled_from(["true", "false"]))
    if kind == "mixed":
        return draw(st.sampled_from(MIXED_CONDITIONS))
    if kind == "not":
        return f"!({draw(conditions(depth + 1))})"
    op = "&&" if kind == "and" else "||"
    return f"({draw(conditions(depth + 1))}) {op} ({draw(conditions(depth + 1))})"


@st.composite
def assignments(draw):
    kind = draw(st.sampled_from(["int", "int", "bool", "string", "compound"]))
    op = draw(st.sampled_from([":=", ":=", "="]))
    if kind == "int":
        key = draw(st.sampled_from(INT_KEYS + ("u0",)))
        value = draw(st.one_of(int_atoms, st.builds(lambda a: f"{a} + 1", int_atoms)))
        return f"{key} {op} {value}"
    if kind == "compound":
        return f"{draw(st.sampled_from(INT_KEYS))} {draw(st.sampled_from(['+=', '-=']))} 1"
    if kind == "bool":
        return f"b0 {op} {draw(st.sampled_from(['true', 'false']))}"
    key = draw(st.sampled_from(STRING_KEYS))
    return f"{key} {op} '{draw(st.sampled_from(STORED_STRINGS))}'"


@st.composite
def scripts(draw):
    return "; ".join(draw(st.lists(assignments(), min_size=1, max_size=2)))


# ---------------------------------------------------------------- leaf models

@st.composite
def leaf_model(draw, node_id: str, kind: str) -> LeafModel:
    model_conditions = st.one_of(
        st.sampled_from(["sensor.f", "!sensor.f", "sensor.n > 0", "sensor.n == 2",
                         "world.moving", "world.w < 2"]),
        conditions())
    outcomes = []
    for status in draw(st.lists(st.sampled_from(["SUCCESS", "FAILURE"]), min_size=0,
                                max_size=2, unique=True)):
        when = draw(st.one_of(st.none(), model_conditions))
        outcomes.append(Outcome(status, None if when is None else Source.expression(when, HERE)))
    effects = {}
    effect_names = ["on_success", "on_failure"]
    if kind == "async_action":
        effect_names += ["on_start", "on_running", "on_halted"]
    world_scripts = st.sampled_from(["world.moving = true", "world.moving = false",
                                     "world.w := 1", "world.w += 1", "world.w = 0"])
    for name in draw(st.lists(st.sampled_from(effect_names), max_size=3, unique=True)):
        effects[name] = Source.script(draw(st.one_of(world_scripts, assignments())), HERE)
    writes = {}
    if kind != "condition" and draw(st.booleans()):
        written = draw(st.one_of(st.none(), st.sampled_from(["2", "i0", "sensor.n"])))
        if kind == "async_action":
            written = None
        writes["out"] = None if written is None else Source.expression(written, HERE)
    running = None
    if kind == "async_action":
        low = draw(st.integers(0, 2))
        high = draw(st.one_of(st.none(), st.integers(low, low + 2)))
        running = Duration(low, high)
    return LeafModel(node_id, kind, HERE, outcomes=tuple(outcomes), running=running,
                     writes=writes, effects=effects)


def environment(leaves: dict[str, LeafModel]) -> Environment:
    """The generated trees' environment with these leaf models."""
    sensors = {name: Sensor(name, domain, HERE) for name, domain in SENSORS.items()}
    world = {name: WorldVariable(name, domain, initial, HERE)
             for name, (domain, initial) in WORLD.items()}
    return Environment(path="<generated>", tree=None, main_tree=None,
                       tick_period_ms=TICK_MS, blackboard=dict(INITIAL),
                       blackboard_domains=dict(DOMAINS), sensors=sensors, world=world,
                       leaves=leaves, assumptions={}, properties={})


@st.composite
def environments(draw) -> Environment:
    return environment({node_id: draw(leaf_model(node_id, kind))
                        for node_id, kind in CUSTOM.items() if draw(st.integers(0, 4)) > 0})


# ---------------------------------------------------------------- trees

def _attributes(pairs) -> str:
    def quoted(text: str) -> str:
        return (text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
                .replace('"', "&quot;"))
    return "".join(f' {name}="{quoted(value)}"' for name, value in pairs)


class _Names:
    def __init__(self):
        self.count = 0

    def next(self) -> str:
        self.count += 1
        return f"n{self.count}"


@st.composite
def _condition_attributes(draw):
    pairs = []
    if draw(st.integers(0, 5)) == 0:
        for attribute in draw(st.lists(st.sampled_from(
                ["_skipIf", "_failureIf", "_successIf", "_while"]), max_size=2, unique=True)):
            pairs.append((attribute, draw(conditions())))
    if draw(st.integers(0, 5)) == 0:
        for attribute in draw(st.lists(st.sampled_from(
                ["_onSuccess", "_onFailure", "_post", "_onHalted"]), max_size=2, unique=True)):
            pairs.append((attribute, draw(scripts())))
    return pairs


LEAVES = ("AlwaysSuccess", "AlwaysFailure", "Script", "ScriptCondition", "SetBlackboard",
          "UnsetBlackboard", "WasEntryUpdated", "Sleep", "Check", "Act", "Job")
CONTROLS = ("Sequence", "Fallback", "ReactiveSequence", "ReactiveFallback",
            "AsyncSequence", "AsyncFallback", "SequenceWithMemory", "Parallel",
            "ParallelAll", "IfThenElse", "WhileDoElse", "Switch")
DECORATORS = ("Inverter", "ForceSuccess", "ForceFailure", "KeepRunningUntilFailure",
              "Repeat", "RetryUntilSuccessful", "RunOnce", "Precondition", "Delay",
              "Timeout", "LoopInt", "LoopBool", "LoopDouble", "LoopString",
              "SkipUnlessUpdated", "WaitValueUpdate")
NAV2_CONTROLS = ("PipelineSequence", "RecoveryNode", "RoundRobin", "NonblockingSequence",
                 "PauseResumeController", "PersistentSequence")
CHILD_INDEX_PORTS = ("{i0}", "{i1}", "{d0}", "1", "x")
"""PersistentSequence's `current_child_idx`: an entry set from the start, one that starts
empty, one that may be negative, and literals (one that does not convert)."""
NAV2_DECORATORS = ("RateController", "SingleTrigger", "DistanceController", "SpeedController",
                   "GoalUpdatedController", "PathLongerOnApproach", "GoalUpdater")


def _kind(draw, builtins: tuple[str, ...], nav2: tuple[str, ...], with_nav2: bool) -> str:
    if with_nav2 and draw(st.booleans()):
        return draw(st.sampled_from(nav2))
    return draw(st.sampled_from(builtins))


@st.composite
def _leaf(draw, names: _Names, indent: str) -> str:
    kind = draw(st.sampled_from(LEAVES))
    pairs = [("name", names.next())]
    if kind in ("Script",):
        pairs.append(("code", draw(scripts())))
    elif kind == "ScriptCondition":
        pairs.append(("code", draw(conditions())))
    elif kind == "SetBlackboard":
        key = draw(st.sampled_from(STRING_KEYS + INT_KEYS))
        if key in STRING_KEYS:
            value = draw(st.one_of(st.sampled_from(STORED_STRINGS),
                                   st.sampled_from(STRING_KEYS).map(lambda k: f"{{{k}}}")))
        else:
            value = draw(st.one_of(
                st.sampled_from(INT_KEYS + ("u0",)).map(lambda k: f"{{{k}}}"),
                st.sampled_from(("5", "1e1", " 5", "+5", "5abc", "0x5", "-0"))))
        pairs += [("output_key", key), ("value", value)]
    elif kind == "UnsetBlackboard":
        pairs.append(("key", draw(st.sampled_from(REMOVABLE_KEYS))))
    elif kind == "WasEntryUpdated":
        key = draw(st.sampled_from(WATCHED_KEYS))
        pairs.append(("entry", draw(st.sampled_from([key, f"{{{key}}}"]))))
    elif kind == "Sleep":
        pairs.append(("msec", str(TICK_MS * draw(st.integers(0, 2)))))
    elif kind in ("Act", "Job") and draw(st.booleans()):
        key = draw(st.sampled_from(INT_KEYS if kind == "Act" else STRING_KEYS))
        pairs.append(("out", f"{{{key}}}"))
    pairs += draw(_condition_attributes())
    return f"{indent}<{kind}{_attributes(pairs)}/>\n"


@st.composite
def _node(draw, names: _Names, depth: int, indent: str, subtrees: tuple[str, ...],
          nav2: bool = False) -> str:
    choices = ["leaf"]
    if depth > 0:
        choices += ["control"] * 3 + ["decorator"] * 2
        if subtrees:
            choices.append("subtree")
    what = draw(st.sampled_from(choices))
    if what == "leaf":
        return draw(_leaf(names, indent))
    if what == "subtree":
        return draw(_subtree_instance(names, indent, subtrees))
    inner = indent + "  "

    def children(low: int, high: int) -> str:
        count = draw(st.integers(low, high))
        return "".join(draw(_node(names, depth - 1, inner, subtrees, nav2))
                       for _ in range(count))

    pairs = [("name", names.next())]
    if what == "decorator":
        kind = _kind(draw, DECORATORS, NAV2_DECORATORS, nav2)
        pairs += draw(_decorator_ports(kind))
        body = children(1, 1)
    else:
        kind = _kind(draw, CONTROLS, NAV2_CONTROLS, nav2)
        if kind == "RecoveryNode":
            if draw(st.booleans()):
                pairs.append(("number_of_retries", str(draw(st.integers(0, 3)))))
            body = children(2, 2)
        elif kind == "Switch":
            cases = draw(st.integers(2, 6))
            kind = f"Switch{cases}"
            pairs.append(("variable", "{" + draw(st.sampled_from(("s0", "s1", "mode"))) + "}"))
            for k in range(cases):
                if draw(st.integers(0, 5)):
                    pairs.append((f"case_{k + 1}", draw(st.sampled_from(STRINGS + CASES))))
            body = children(cases + 1, cases + 1)
        elif kind in ("IfThenElse", "WhileDoElse"):
            body = children(2, 3)
        elif kind == "PersistentSequence":
            pairs.append(("current_child_idx", draw(st.sampled_from(CHILD_INDEX_PORTS))))
            body = children(1, 3)
        elif kind == "PauseResumeController":
            body = children(1, 4)
        else:
            if kind == "Parallel":
                for port in ("success_count", "failure_count"):
                    if draw(st.booleans()):
                        pairs.append((port, str(draw(st.integers(-5, 3)))))
            elif kind == "ParallelAll" and draw(st.booleans()):
                pairs.append(("max_failures", str(draw(st.integers(-5, 3)))))
            elif kind == "RoundRobin" and draw(st.booleans()):
                pairs.append(("wrap_around", draw(st.sampled_from(["true", "false"]))))
            body = children(1, 3)
    pairs += draw(_condition_attributes())
    return f"{indent}<{kind}{_attributes(pairs)}>\n{body}{indent}</{kind}>\n"


@st.composite
def _decorator_ports(draw, kind: str):
    counts = st.one_of(st.integers(-1, 3).map(str), st.sampled_from(PORT_INTEGERS))
    if kind == "Repeat":
        return [("num_cycles", draw(counts))]
    if kind == "RetryUntilSuccessful":
        return [("num_attempts", draw(counts))]
    if kind == "RunOnce":
        return [("then_skip", draw(st.sampled_from(["true", "false", "True", "0", "yes"])))]
    if kind == "Precondition":
        pairs = [("if", draw(conditions()))]
        if draw(st.booleans()):
            pairs.append(("else", draw(st.sampled_from(["SUCCESS", "FAILURE", "RUNNING",
                                                        "SKIPPED"]))))
        return pairs
    if kind == "Delay":
        return [("delay_msec", str(TICK_MS * draw(st.integers(0, 2))))]
    if kind == "Timeout":
        return [("msec", str(TICK_MS * draw(st.integers(0, 3))))]
    if kind.startswith("Loop"):
        items, key = {
            "LoopInt": (st.sampled_from(["1", "2", "7", "2x", "1e1", ""]),
                        st.sampled_from(INT_KEYS)),
            "LoopBool": (st.sampled_from(["true", "false", "1", "0"]), st.just("b0")),
            "LoopDouble": (st.sampled_from(["-1", "2", "3"]), st.just("d0")),
            "LoopString": (st.sampled_from(STORED_STRINGS), st.sampled_from(STRING_KEYS)),
        }[kind]
        pairs = [("queue", ";".join(draw(st.lists(items, max_size=3)))),
                 ("value", "{" + draw(key) + "}")]
        if draw(st.booleans()):
            pairs.append(("if_empty", draw(st.sampled_from(["SUCCESS", "FAILURE",
                                                            "SKIPPED"]))))
        return pairs
    if kind == "RateController" and draw(st.booleans()):
        hz = draw(st.sampled_from(["20", "10", "5", "3.3", "2.5"]))
        return [("hz", hz)]
    if kind == "GoalUpdater":
        keys = st.sampled_from(INT_KEYS + STRING_KEYS).map(lambda k: f"{{{k}}}")
        return [(port, draw(keys)) for port in ("output_goal", "output_goals")
                if draw(st.booleans())]
    if kind in ("SkipUnlessUpdated", "WaitValueUpdate"):
        key = draw(st.sampled_from(WATCHED_KEYS))
        return [("entry", draw(st.sampled_from([key, f"{{{key}}}"])))]
    return []


@st.composite
def _subtree_instance(draw, names: _Names, indent: str, subtrees: tuple[str, ...]) -> str:
    tree_id = draw(st.sampled_from(subtrees))
    pairs = [("ID", tree_id), ("name", names.next())]
    for key in draw(st.lists(st.sampled_from(INT_KEYS + BOOL_KEYS + STRING_KEYS + ("u0",)),
                             max_size=3, unique=True)):
        same_domain = [k for k in DOMAINS if DOMAINS[k] == DOMAINS[key] and k != "mode"]
        target = draw(st.sampled_from(same_domain))
        pairs.append((key, "{=}" if target == key and draw(st.booleans()) else f"{{{target}}}"))
    if draw(st.booleans()):
        pairs.append(("mode", draw(st.sampled_from(STRINGS + CASES))))
    if draw(st.booleans()):
        pairs.append(("_autoremap", "true"))
    return f"{indent}<SubTree{_attributes(pairs)}/>\n"


def document(main: str, *subtrees: str) -> str:
    """A document around the XML of a main tree body (and of `Sub0`, `Sub1`, ...)."""
    trees = "".join(f'  <BehaviorTree ID="Sub{k}">\n{body}\n  </BehaviorTree>\n'
                    for k, body in enumerate(subtrees))
    return (f'<root BTCPP_format="4" main_tree_to_execute="Main">\n'
            f'  <BehaviorTree ID="Main">\n{main}\n  </BehaviorTree>\n'
            + trees + MODELS + "</root>\n")


MODELS = """  <TreeNodesModel>
    <Condition ID="Check"/>
    <Action ID="Act"><output_port name="out"/></Action>
    <Action ID="Job"><output_port name="out"/></Action>
  </TreeNodesModel>
"""


@st.composite
def documents(draw, max_depth: int = 3, nav2: bool = False) -> str:
    """The XML of a document: `Main`, and subtrees `Sub0` (leaves and Sub-free nodes)
    and `Sub1` (which may instantiate `Sub0`)."""
    names = _Names()
    count = draw(st.integers(0, 2))
    trees = []
    available: tuple[str, ...] = ()
    for k in range(count):
        body = draw(_node(names, draw(st.integers(0, 2)), "    ", available, nav2))
        trees.append(f'  <BehaviorTree ID="Sub{k}">\n{body}  </BehaviorTree>\n')
        available += (f"Sub{k}",)
    main = draw(_node(names, max_depth, "    ", available, nav2))
    return (f'<root BTCPP_format="4" main_tree_to_execute="Main">\n'
            f'  <BehaviorTree ID="Main">\n{main}  </BehaviorTree>\n'
            + "".join(trees) + MODELS + "</root>\n")


@st.composite
def cases(draw, max_depth: int = 3, nav2: bool = False) -> Case:
    env = draw(environments())
    xml = draw(documents(max_depth, nav2))
    return Case(xml, env, tuple(CUSTOM))
