"""What a spec file says about the world a tree runs in.

A spec (TOML, see `btverify.spec.load`) gives btverify everything the XML does not:
the sensors and their domains, world variables, a model for each custom leaf, the tick
period, the initial blackboard, fairness assumptions, and the properties to check. A
robot's node library (its leaf models, sensors and world) lives in one file that the
specs of all its trees import.

These classes are the contract between the spec loader and its consumers (compiler,
property checker, CLI). Every user-written expression is kept as a `Source`: the text,
where it stands, so that any later error points at the spec line, and its parse tree,
parsed once when the spec is loaded and used by every consumer. Expressions use
BehaviorTree.CPP's script language (`btverify.script`), with `sensor.<name>` and
`world.<name>` naming sensors and world variables, and bare names the blackboard.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

from btverify.document import Location
from btverify.properties import ast as formula_ast
from btverify.properties.parser import parse_formula
from btverify.script import ast as script_ast
from btverify.script.lexer import Dialect
from btverify.script.parser import parse_expression, parse_script


@dataclass(frozen=True, slots=True)
class Source:
    """A piece of user text (an expression, a script or a formula), where it was
    written, and its parse tree (offsets into `text`). The loader parses each text once;
    consumers read `tree`, never `text`, for its meaning."""

    text: str
    location: Location
    tree: script_ast.Expr | script_ast.Program | formula_ast.Formula = \
        field(compare=False, repr=False)

    @classmethod
    def expression(cls, text: str, location: Location) -> Source:
        """A spec expression (`Dialect.SPEC`). Raises `ScriptSyntaxError`."""
        return cls(text, location, parse_expression(text, location, Dialect.SPEC))

    @classmethod
    def script(cls, text: str, location: Location) -> Source:
        """A spec script (`Dialect.SPEC`). Raises `ScriptSyntaxError`."""
        return cls(text, location, parse_script(text, location, Dialect.SPEC))

    @classmethod
    def formula(cls, text: str, location: Location) -> Source:
        """A property or assumption formula. Raises `ScriptSyntaxError`."""
        return cls(text, location, parse_formula(text, location))


@dataclass(frozen=True, slots=True)
class BoolDomain:
    pass


@dataclass(frozen=True, slots=True)
class IntDomain:
    """Integers `low..high` inclusive. Leaving the range is reported, never wrapped."""

    low: int
    high: int


@dataclass(frozen=True, slots=True)
class EnumDomain:
    """Strings. `values` are the constants that matter; `open` adds one value standing
    for every other string (the abstraction of DESIGN.md: equality stays exact)."""

    values: tuple[str, ...]
    open: bool = True


Domain = BoolDomain | IntDomain | EnumDomain
Value = bool | int | str


@dataclass(frozen=True, slots=True)
class Sensor:
    """An input sampled once per tick. Between ticks it takes any value of its domain
    unless `constraint` (an expression over `prev(x)`-style references, see the spec
    loader) narrows it. `initial` None: any value at the first tick."""

    name: str
    domain: Domain
    location: Location
    initial: Value | None = None
    constraint: Source | None = None


@dataclass(frozen=True, slots=True)
class WorldVariable:
    """A fact about the robot or its surroundings that leaf effects change."""

    name: str
    domain: Domain
    initial: Value
    location: Location


@dataclass(frozen=True, slots=True)
class Outcome:
    """A status a leaf may return; `when` None means always possible."""

    status: str  # "SUCCESS" | "FAILURE" | "RUNNING" (conditions may not model RUNNING)
    when: Source | None = None


@dataclass(frozen=True, slots=True)
class Duration:
    """How many ticks an async action stays RUNNING before completing: `low..high`,
    `high` None meaning unbounded (then only fairness makes it finish)."""

    low: int
    high: int | None


@dataclass(frozen=True, slots=True)
class LeafModel:
    """The abstraction of one custom node ID.

    `kind`: "condition", "sync_action" or "async_action". `outcomes`: what it may return
    when it completes, each possibly guarded. `running`: async actions only. `writes`:
    output port -> expression of the value it writes (None: any value of the port's
    domain). `effects`: "on_start", "on_running", "on_success", "on_failure",
    "on_halted" -> script over `world.*` (and the blackboard).
    """

    node_id: str
    kind: str
    location: Location
    outcomes: tuple[Outcome, ...] = ()
    running: Duration | None = None
    writes: Mapping[str, Source | None] = field(default_factory=dict)
    effects: Mapping[str, Source] = field(default_factory=dict)
    description: str = ""


@dataclass(frozen=True, slots=True)
class CustomNode:
    """What a spec says a team's own node kind does (`[nodes.NODE_ID]`).

    `behaves_as`: the ID of a builtin or pack node whose semantics it has, with `ports`
    mapping this node's port names to that node's (ports not listed keep their name);
    None when `havoc` (the sound over-approximation, stated on purpose). `kind`: the
    kind the spec says it has ("control", "decorator", "action", "condition"), or None.
    """

    node_id: str
    location: Location
    behaves_as: str | None = None
    ports: Mapping[str, str] = field(default_factory=dict)
    havoc: bool = False
    kind: str | None = None
    description: str = ""


@dataclass(frozen=True, slots=True)
class Assumption:
    """A fairness assumption (an LTL formula, typically `G F p`) under which liveness is
    checked."""

    name: str
    formula: Source
    location: Location


@dataclass(frozen=True, slots=True)
class PropertySpec:
    """A property: a name, a sentence for humans, the formula, and the XML nodes it is
    about (names or paths), so that a violation points at a line of the tree."""

    name: str
    text: str
    formula: Source
    location: Location
    nodes: tuple[str, ...] = ()
    assumptions: tuple[str, ...] | None = None  # None: every declared assumption


@dataclass(frozen=True)
class Environment:
    """A loaded spec, imports merged."""

    path: str
    tree: str | None
    main_tree: str | None
    tick_period_ms: int
    blackboard: Mapping[str, Value]
    blackboard_domains: Mapping[str, Domain]
    sensors: Mapping[str, Sensor]
    world: Mapping[str, WorldVariable]
    leaves: Mapping[str, LeafModel]
    assumptions: Mapping[str, Assumption]
    properties: Mapping[str, PropertySpec]
    files: tuple[str, ...] = ()
    custom_nodes: Mapping[str, CustomNode] = field(default_factory=dict)
    run_model: str = "forever"
    """`[run] model`: "forever" (the application restarts the root each time it
    completes) or "once" (the run ends when the root completes, as one Nav2 goal or
    one MoveIt Pro objective)."""
