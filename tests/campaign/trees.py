"""Random tree/spec/property sets for the check-level differential test.

`random_case(seed)` draws, from `random.Random(seed)` alone (so a seed names a case for
ever, as long as this file does not change), a `Case`: a BT.CPP 4 document over every
builtin node (controls, decorators, leaves, SubTrees with `{key}`/literal/`_autoremap`
remapping, pre/post-condition attributes), custom leaves of the three kinds with models
whose outcomes are free or guarded by sensors and entries, a custom leaf without a model
(havoc), and the spec TOML with `PROPERTIES` properties (safety over statuses, events and entries
with past operators; response/recurrence properties under fairness assumptions).

The scripts stay inside what the spec's domains and BT.CPP's types agree on (integers in
range, strings assigned to string entries, no entry read before it has a value), so that
a disagreement found is about verdicts, not about a known modelling limit. `real_engine`
tells whether the case can also run in behaviortreepy: no wall-clock timer with a non-zero
duration (they race with real time there), and no custom node with children.
"""

from __future__ import annotations

import random
from dataclasses import dataclass

from .formulas import Formula, Vocabulary, random_liveness, random_safety, render

TICK_MS = 100
PROPERTIES = 8
"""Properties per case (the last two liveness): they share one compilation and one
executor search."""
HAVOC_CONTROLS = ("Mystery", "Enigma")
"""The custom nodes with children and no model (a control node and a decorator), drawn
when `random_case(seed, havoc_controls=True)` (the campaign command): check
over-approximates them as havoc controls and the executor search drives them through
the same oracle choices. They branch so much that the suite's sample leaves them out."""

INT_KEY, BOOL_KEY, STR_KEY = "i0", "b0", "s0"
STRINGS = ("a", "b", "c")
NUMERALS = ("0", "1", "01", " 1", "1.0", "10", "1e1", "-0")
"""Values of the open string entry `n0`: strings that a Switch compares as integers or
reals when they are not equal as strings (BT.CPP `SwitchNode`)."""
ENTRIES = {INT_KEY: ("int", (0, 1, 2, 3)), BOOL_KEY: ("bool",), STR_KEY: ("str", STRINGS),
           "n0": ("str", NUMERALS)}
WORLD = {"moving": ("bool",), "w": ("int", (0, 1, 2, 3))}
SENSORS = {"f": ("bool",), "n": ("int", (0, 1, 2))}
CUSTOM_KINDS = {"Check": "condition", "Act": "sync_action", "Job": "async_action",
                "Free": "havoc"}

CONDITIONS = ("i0 < 2", "i0 >= 1", "i0 == 3", "b0", "!b0", "s0 == 'a'", "s0 != 'b'",
              "i0 > 0 && b0", "true", "false")
SCRIPTS = ("i0 := i0 < 3 ? i0 + 1 : 0", "i0 := 0", "i0 := 2", "b0 := true",
           "b0 := !b0", "s0 := 'b'", "s0 := 'c'", "b0 := i0 > 1",
           "i0 := 1; s0 := 'a'")
GUARDS = ("sensor.f", "!sensor.f", "sensor.n > 0", "sensor.n == 2", "world.moving",
          "world.w < 2", "i0 > 1", "b0")
EFFECTS = ("world.moving = true", "world.moving = false", "world.w := 1", "world.w := 0",
           "world.w := 3")

ODD_CONDITIONS = ("0 < 0 / 0", "0 / 0 == 0 / 0", "0 / 0 != 0 / 0", "1 / 0 > i0",
                  "-1 / 0 < i0", "i0 + 0.5 > 1", "s0 == 42", "s0 < 5", "s0 < '5'",
                  "s0 == i0", "s0 == true", "s0", "i0", "n0 == 1", "n0 < 2")
"""Conditions BT.CPP evaluates with its own rules: NaN and infinities, strings compared
with numbers or bools (converted, or thrown at), strings and ints used as conditions."""
ODD_SCRIPTS = ("i0 := i0 + 1", "i0 := '2'", "i0 := '1e1'", "n0 := '01'", "n0 := '1.0'",
               "n0 := '1e1'", "n0 := ' 1'", "n0 := '-0'", "b0 := s0", "i0 := 0 / 0")
"""Scripts that leave a range, store a string into an int entry, or convert."""
CONTROLS = ("Sequence", "Fallback", "ReactiveSequence", "ReactiveFallback",
            "AsyncSequence", "AsyncFallback", "SequenceWithMemory", "Parallel",
            "ParallelAll", "IfThenElse", "WhileDoElse", "Switch2", "Switch3", "Switch4")
DECORATORS = ("Inverter", "ForceSuccess", "ForceFailure", "KeepRunningUntilFailure",
              "Repeat", "RetryUntilSuccessful", "RunOnce", "Precondition", "Delay",
              "Timeout", "LoopInt", "LoopBool", "LoopDouble", "LoopString", "SkipUnlessUpdated",
              "WaitValueUpdate")
LEAVES = ("AlwaysSuccess", "AlwaysFailure", "Script", "ScriptCondition", "SetBlackboard",
          "UnsetBlackboard", "WasEntryUpdated", "Sleep", "Check", "Act", "Job", "Job",
          "Free")
TIMED = ("Delay", "Timeout", "Sleep")
INT_LITERALS = ("1_0", "3abc", "3.0", "0x3", " 3", "+3", "2 ")
"""Integer port literals BT.CPP reads its own way (leading digits, refusals)."""
INT_STRINGS = ("1e1", "2abc", "0x5", " 5", "+5", "3", "4")
"""Strings SetBlackboard stores into the int entry (converted by BT.CPP's rules)."""


@dataclass(frozen=True)
class Case:
    seed: int
    xml: str
    spec: str
    properties: tuple[tuple[str, Formula, tuple[str, ...]], ...]
    """(name, formula, assumption names)."""
    assumptions: tuple[tuple[str, Formula], ...]
    real_engine: bool


def _quoted(text: str) -> str:
    return (text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
            .replace('"', "&quot;"))


class _Builder:
    def __init__(self, rng: random.Random, timed: bool, havoc_controls: bool):
        self.rng = rng
        self.timed = timed
        self.havoc_controls = havoc_controls
        self.names: list[str] = []
        self.leaf_budget = 3        # custom leaf instances: each one multiplies the search
        self.used_custom: set[str] = set()
        self.async_names: list[str] = []
        self.subtrees: tuple[str, ...] = ()
        self.instantiated: set[str] = set()
        self.real = True

    def name(self) -> str:
        self.names.append(f"n{len(self.names) + 1}")
        return self.names[-1]

    def conditions(self) -> list[tuple[str, str]]:
        rng, pairs = self.rng, []
        if rng.random() < 0.15:
            pairs.append((rng.choice(["_skipIf", "_failureIf", "_successIf", "_while"]),
                          self.condition()))
        if rng.random() < 0.15:
            pairs.append((rng.choice(["_onSuccess", "_onFailure", "_post", "_onHalted"]),
                          self.script()))
        return pairs

    def condition(self) -> str:
        return self.rng.choice(ODD_CONDITIONS if self.rng.random() < 0.1 else CONDITIONS)

    def script(self) -> str:
        return self.rng.choice(ODD_SCRIPTS if self.rng.random() < 0.1 else SCRIPTS)

    def int_port(self, low: int, high: int) -> str:
        if self.rng.random() < 0.05:
            return self.rng.choice(INT_LITERALS)
        return str(self.rng.randint(low, high))

    def element(self, tag: str, pairs: list[tuple[str, str]], body: str, indent: str) -> str:
        attributes = "".join(f' {key}="{_quoted(value)}"' for key, value in pairs)
        if not body:
            return f"{indent}<{tag}{attributes}/>\n"
        return f"{indent}<{tag}{attributes}>\n{body}{indent}</{tag}>\n"

    def node(self, depth: int, indent: str) -> str:
        rng = self.rng
        choices = ["leaf"] * 2
        if depth > 0:
            choices += ["control"] * 3 + ["decorator"] * 2
            if set(self.subtrees) - self.instantiated:
                choices.append("subtree")
            if self.havoc_controls:
                choices.append("mystery")
        what = rng.choice(choices)
        if what == "leaf":
            return self.leaf(indent)
        if what == "subtree":
            return self.subtree(indent)
        name = self.name()
        inner = indent + "  "
        if what == "mystery":
            self.real = False
            tag = rng.choice(HAVOC_CONTROLS)
            self.used_custom.add(tag)
            count = rng.randint(1, 3) if tag == "Mystery" else 1
            body = "".join(self.node(depth - 1, inner) for _ in range(count))
            return self.element(tag, [("name", name)] + self.conditions(), body, indent)
        if what == "decorator":
            tag = rng.choice(DECORATORS)
            pairs = [("name", name)] + self.decorator_ports(tag)
            body = self.node(depth - 1, inner)
        else:
            tag = rng.choice(CONTROLS)
            pairs = [("name", name)]
            if tag.startswith("Switch"):
                cases = int(tag[-1])
                key, values = rng.choice([(STR_KEY, STRINGS), (STR_KEY, STRINGS),
                                          ("n0", NUMERALS)])
                pairs.append(("variable", f"{{{key}}}"))
                pairs += [(f"case_{k + 1}", rng.choice(values)) for k in range(cases)]
                count = cases + 1
            elif tag in ("IfThenElse", "WhileDoElse"):
                count = rng.randint(2, 3)
            else:
                count = rng.randint(1, 3)
                if tag == "Parallel":
                    for port in ("success_count", "failure_count"):
                        if rng.random() < 0.5:
                            pairs.append((port, str(rng.randint(-count - 3, count + 1))))
                elif tag == "ParallelAll" and rng.random() < 0.5:
                    pairs.append(("max_failures", str(rng.randint(-3, count + 1))))
            body = "".join(self.node(depth - 1, inner) for _ in range(count))
        return self.element(tag, pairs + self.conditions(), body, indent)

    def timer(self, ticks: tuple[int, ...]) -> str:
        if not self.timed:
            return "0"
        return str(TICK_MS * self.rng.choice(ticks))

    def decorator_ports(self, tag: str) -> list[tuple[str, str]]:
        rng = self.rng
        if tag == "Repeat":
            return [("num_cycles", self.int_port(-3, 3))]
        if tag == "RetryUntilSuccessful":
            return [("num_attempts", self.int_port(-3, 3))]
        if tag == "RunOnce":
            return [("then_skip", rng.choice(["true", "false"]))]
        if tag == "Precondition":
            return [("if", self.condition()),
                    ("else", rng.choice(["SUCCESS", "FAILURE", "RUNNING", "SKIPPED"]))]
        if tag == "Delay":
            if not self.timed:
                self.real = False   # Delay 0 races with the timer thread in BT.CPP
            return [("delay_msec", self.timer((0, 1, 2)))]
        if tag == "Timeout":
            return [("msec", self.timer((0, 1, 2, 3)))]
        if tag == "LoopInt":
            return [("queue", rng.choice(["1;2", "3", "0;1;2"])), ("value", "{l0}")] \
                + self.if_empty()
        if tag == "LoopBool":
            return [("queue", rng.choice(["true;false", "false"])), ("value", "{l1}")] \
                + self.if_empty()
        if tag == "LoopDouble":
            return [("queue", rng.choice(["1.5;2", "0.5"])), ("value", "{l3}")] \
                + self.if_empty()
        if tag == "LoopString":
            return [("queue", rng.choice(["a;b", "c"])), ("value", "{l2}"),
                    ("if_empty", rng.choice(["SUCCESS", "FAILURE", "SKIPPED"]))]
        if tag in ("SkipUnlessUpdated", "WaitValueUpdate"):
            return [("entry", rng.choice([INT_KEY, BOOL_KEY, "{s0}"]))]
        return []

    def if_empty(self) -> list[tuple[str, str]]:
        if self.rng.random() < 0.5:
            return []
        return [("if_empty", self.rng.choice(["SUCCESS", "FAILURE", "SKIPPED"]))]

    def leaf(self, indent: str) -> str:
        rng = self.rng
        tag = rng.choice(LEAVES)
        if tag in CUSTOM_KINDS and self.leaf_budget == 0:
            tag = rng.choice(("AlwaysSuccess", "AlwaysFailure", "Script", "ScriptCondition"))
        name = self.name()
        pairs = [("name", name)]
        if tag in CUSTOM_KINDS:
            self.leaf_budget -= 1
            self.used_custom.add(tag)
            if tag in ("Job", "Free"):
                self.async_names.append(name)
        elif tag == "Script":
            pairs.append(("code", self.script()))
        elif tag == "ScriptCondition":
            pairs.append(("code", self.condition()))
        elif tag == "SetBlackboard":
            key, values = rng.choice([("t0", ("x", "y")), ("t0", ("x", "y")),
                                      (STR_KEY, STRINGS), (INT_KEY, INT_STRINGS),
                                      ("n0", NUMERALS)])
            pairs += [("output_key", key), ("value", rng.choice(values))]
        elif tag == "UnsetBlackboard":
            pairs.append(("key", "t0"))
        elif tag == "WasEntryUpdated":
            pairs.append(("entry", rng.choice([INT_KEY, "{b0}", STR_KEY])))
        elif tag == "Sleep":
            pairs.append(("msec", self.timer((0, 1, 2))))
        return self.element(tag, pairs + self.conditions(), "", indent)

    def subtree(self, indent: str) -> str:
        rng = self.rng
        tree_id = rng.choice(sorted(set(self.subtrees) - self.instantiated))
        self.instantiated.add(tree_id)
        pairs = [("ID", tree_id), ("name", self.name())]
        style = rng.choice(["links", "autoremap", "literal"])
        if style == "autoremap":
            pairs.append(("_autoremap", "true"))
        else:
            for key in rng.sample([INT_KEY, BOOL_KEY, STR_KEY], rng.randint(1, 3)):
                pairs.append((key, rng.choice([f"{{{key}}}", "{=}"])))
            if style == "literal":
                key, value = rng.choice([(STR_KEY, rng.choice(STRINGS)),
                                         (INT_KEY, str(rng.randint(0, 3))),
                                         (BOOL_KEY, rng.choice(["true", "false"])),
                                         ("n0", rng.choice(NUMERALS))])
                pairs.append((key, value))
                pairs = list(dict(pairs).items())
        return self.element("SubTree", pairs, "", indent)


def _models(rng: random.Random, used: set[str]) -> str:
    out = []
    for node_id in sorted(used):
        kind = CUSTOM_KINDS.get(node_id)
        if kind in (None, "havoc"):
            continue
        lines = [f"[leaves.{node_id}]", f'kind = "{kind}"']
        style = rng.choice(["free", "guarded", "success"])
        if style == "free":
            lines.append('outcomes = ["SUCCESS", "FAILURE"]')
        elif style == "success":
            lines.append('outcomes = ["SUCCESS"]')
        else:
            guard = rng.choice(GUARDS)
            other = rng.choice(["true", f"!({guard})"])
            lines.append(f'outcomes = {{ SUCCESS = "{guard}", FAILURE = "{other}" }}')
        if kind == "async_action":
            low = rng.randint(0, 1)
            high = rng.choice([low, low + 1, '"inf"'])
            lines.append(f"running = [{low}, {high}]")
        for effect in rng.sample(["on_success", "on_failure", "on_start", "on_halted"]
                                 if kind == "async_action" else ["on_success", "on_failure"],
                                 rng.randint(0, 2)):
            lines.append(f'{effect} = "{rng.choice(EFFECTS)}"')
        out.append("\n".join(lines))
    return "\n\n".join(out)


SPEC_HEAD = f"""tick_period_ms = {TICK_MS}

[sensors.f]
type = "bool"

[sensors.n]
type = "int"
range = [0, 2]

[world.moving]
type = "bool"
initial = false

[world.w]
type = "int"
range = [0, 3]
initial = 0

[blackboard]
i0 = {{ type = "int", range = [0, 3], initial = 0 }}
b0 = {{ type = "bool", initial = false }}
s0 = {{ type = "enum", values = ["a", "b", "c"], open = false, initial = "a" }}
t0 = {{ type = "enum", values = ["x", "y", "a", "b", "c"], open = false }}
l0 = {{ type = "int", range = [0, 3] }}
l1 = {{ type = "bool" }}
l2 = {{ type = "enum", values = ["a", "b", "c"], open = false }}
l3 = {{ type = "enum", values = ["1.5", "2", "0.5"], open = true }}
n0 = {{ type = "enum", values = [{", ".join(f'"{v}"' for v in NUMERALS)}], open = true, initial = "0" }}
"""

MODELS_XML = """  <TreeNodesModel>
    <Condition ID="Check"/>
    <Action ID="Act"/>
    <Action ID="Job"/>
    <Action ID="Free"/>
    <Control ID="Mystery"/>
    <Decorator ID="Enigma"/>
  </TreeNodesModel>
"""


def _toml_string(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def random_case(seed: int, havoc_controls: bool = False) -> Case:
    """The case of `seed`; `havoc_controls` adds custom nodes with children and no model
    (`HAVOC_CONTROLS`) to the draw."""
    rng = random.Random(seed)
    timed = rng.random() < 0.25
    builder = _Builder(rng, timed, havoc_controls)
    trees = []
    subtree_names: dict[str, list[str]] = {}
    for k in range(rng.choice([0, 0, 1])):
        before = len(builder.names)
        body = builder.node(rng.randint(0, 2), "    ")
        trees.append(f'  <BehaviorTree ID="Sub{k}">\n{body}  </BehaviorTree>\n')
        builder.subtrees += (f"Sub{k}",)
        subtree_names[f"Sub{k}"] = builder.names[before:]
    main = builder.node(rng.randint(1, 3), "    ")
    for tree_id in set(builder.subtrees) - builder.instantiated:
        builder.names = [n for n in builder.names if n not in subtree_names[tree_id]]
        builder.async_names = [n for n in builder.async_names
                               if n not in subtree_names[tree_id]]
    xml = ('<root BTCPP_format="4" main_tree_to_execute="Main">\n'
           f'  <BehaviorTree ID="Main">\n{main}  </BehaviorTree>\n' + "".join(trees)
           + MODELS_XML + "</root>\n")
    vocabulary = Vocabulary(tuple(builder.names), ENTRIES, WORLD, SENSORS)
    assumptions = [(f"ends{k}", Formula("G", (Formula("->", (
        Formula("running", (name,)),
        Formula("F", (Formula("!", (Formula("running", (name,)),)),)))),)))
        for k, name in enumerate(builder.async_names)]
    properties = []
    for k in range(PROPERTIES):
        if k < PROPERTIES - 2:
            properties.append((f"p{k}", random_safety(rng, vocabulary), ()))
        else:
            properties.append((f"p{k}", random_liveness(rng, vocabulary),
                               tuple(name for name, _ in assumptions)))
    spec = [SPEC_HEAD, _models(rng, builder.used_custom)]
    for name, formula in assumptions:
        spec.append(f"[assume.{name}]\nformula = {_toml_string(render(formula))}")
    for name, formula, used in properties:
        names = ", ".join(f'"{n}"' for n in used)
        spec.append(f"[property.{name}]\nformula = {_toml_string(render(formula))}\n"
                    f"assumptions = [{names}]")
    return Case(seed, xml, "\n\n".join(spec) + "\n", tuple(properties), tuple(assumptions),
                real_engine=builder.real and not timed)


def _formula_json(f: Formula) -> list:
    return [f.op, *[_formula_json(a) if isinstance(a, Formula) else a for a in f.args]]


def _formula_from(data: list) -> Formula:
    op, *args = data
    return Formula(op, tuple(_formula_from(a) if isinstance(a, list) else a for a in args))


def case_to_json(case: Case) -> dict:
    """A case as JSON, to keep a failing one as a regression example."""
    return {"seed": case.seed, "xml": case.xml, "spec": case.spec,
            "properties": [[name, _formula_json(f), list(used)]
                           for name, f, used in case.properties],
            "assumptions": [[name, _formula_json(f)] for name, f in case.assumptions],
            "real_engine": case.real_engine}


def case_from_json(data: dict) -> Case:
    return Case(data["seed"], data["xml"], data["spec"],
                tuple((name, _formula_from(f), tuple(used))
                      for name, f, used in data["properties"]),
                tuple((name, _formula_from(f)) for name, f in data["assumptions"]),
                data["real_engine"])
