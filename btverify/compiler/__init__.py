"""Compile an instantiated tree and its environment into a transition system.

`compile_tree(tree, env)` runs one root tick (`tickExactlyOnce`) symbolically
(`btverify.compiler.context`): first the timer boundary (every pending Delay, Timeout,
Sleep timer advances; a due Timeout halts its child), then `executeTick` of the root, and
when the root completes, only the root is reset to IDLE (docs/semantics/SEMANTICS.md §1.1). Node
models live in `controls/`, `decorators/`, `actions/`, one BT.CPP source each; the
registry (`btverify.nodes`) says which model a node ID has. A node the registry does not
model is havoc: a leaf with any outcome (`actions.models`), a node with children a havoc
control (`controls.havoc`); `havoc_nodes` lists them.

State: the status of every instance (`status.<uid>`), node memories (`index.<uid>`,
`count.<uid>`, ...), blackboard entries (`bb.<key>`, with `presence.<key>` when the entry
can be absent or empty, and `updated.<uid>` flags of the nodes watching it,
`btverify.compiler.entries`), world variables (`world.<name>`),
leaf-model counters, the `first_tick` flag and previous samples of constrained sensors,
and, when some tick can raise a run-time error or leave a spec range, `error` (the last
tick raised) and, with sites of both kinds, `error.runtime` / `error.range` (the first
site it reached is of that kind). A state with
an error has no successor: the run ends where BT.CPP throws, and no run goes on from a
value the abstraction had to cut. Inputs: one sample per sensor per tick
(`sensor.<name>`), one choice per leaf tick (`choice.<uid>`), havoc values written to
output ports (`write.<uid>.<port>`).

The string domains of entries that the spec's properties compare with each other are
first widened to share their listed strings (`btverify.compiler.compared`).

`Compilation` is what consumers use, frozen once made: the system (`system`), the
descriptor of each of its variables (`variables`, `btverify.compiler.variables`), the
atoms of the property language as expressions over state variables, and the inputs of a
tick as a readable view. Observation variables (a node's events and result, a sensor's
sample) are part of the system only when asked for up front: `compile_tree(tree, env,
observations)`, or `compilation.observing(observations)`, which returns another
compilation of the same symbolic tick whose system also declares them. An atom that
reads an observation (`event`, `returned`, `sensor`) is an expression over its
variable; `needed_by(expressions)` lists the observations a set of expressions reads.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property
from typing import Iterable, Mapping

from btverify import nodes
from btverify.compiler.actions.models import ModelLeaf, havoc_model
from btverify.compiler.calm import guessed_calm
from btverify.compiler.compared import with_compared_domains
from btverify.compiler.context import (
    ERROR_KINDS, RETURNED, STATUS, ErrorSite, NodeCompiler, TickContext,
)
from btverify.compiler.controls.havoc import HAVOC_CONTROL
from btverify.compiler.decorators.subtree import SUBTREE
from btverify.compiler.domains import domain_sort, value_of
from btverify.compiler.parsed import ParsedScripts
from btverify.compiler.scripts import ScriptCompiler
from btverify.compiler.skipping import skippable
from btverify.compiler.stored_strings import stored_strings, with_stored_strings
from btverify.compiler.variables import (
    EVENT_KINDS, Choice, Entry, ErrorFlag, FirstTick, NodeEvent, NodeReturned, NodeStatus,
    PortWrite, PreviousSample, RunEnded, SensorObserved, SensorSample, Variable, VariableTable,
    World,
)
from btverify.document import Document, Location, NodeKind
from btverify.errors import InputError
from btverify.instance import Instance, InstanceTree
from btverify.ir.expr import BOOL, Expr, ExprManager, Sort, free_vars
from btverify.ir.system import InputVar, StateVar, TransitionSystem
from btverify.pointer import remapped_key
from btverify.spec.model import Environment


OBSERVATIONS = (NodeEvent, NodeReturned, SensorObserved)
"""The kinds of variable a compilation declares only when asked (`observing`)."""


def has_semantics(node_id: str, document: Document) -> bool:
    """Whether the compiler models the node kind `node_id` of `document` exactly (else
    a node of that ID is havoc: a leaf with any outcome unless the spec models it, a
    node with children a havoc control)."""
    node_type = nodes.resolve(node_id, document.format_version, document.models)
    return node_type is not None and node_type.compiler is not None


def compile_tree(tree: InstanceTree, env: Environment,
                 observations: Iterable[Variable] = ()) -> "Compilation":
    """The transition system of `tree` in `env`, declaring `observations` (see the module
    docstring); InputError for what cannot be compiled.

    Instances that are never RUNNING are found by compiling with a set of *calm*
    instances, first those the outcome rules guess (`calm.guessed_calm`), whose status
    a state says RUNNING is read as IDLE (`TickContext.declare_tree`), then without the
    ones that were wrong, until no calm instance's next status can be RUNNING (the
    next-state expression's equality with RUNNING folds to false). Then no calm
    status is RUNNING in any reachable state (initially IDLE; never set RUNNING), so
    the clamped reads change only unreachable states' transitions: the reachable runs
    are those of the tree. What it saves: a node resets its children when it completes,
    and each reset of a child that may be RUNNING halts its whole subtree, at every
    ancestor (quadratic in depth); a calm child's halt folds away."""
    calm = guessed_calm(tree, env)
    while True:
        tick = _Tick(tree, env, calm)
        restless = tick.restless()
        if not restless:
            return tick.compilation(tuple(observations))
        calm -= restless


class _Tick:
    """The symbolic tick of a tree, built by the constructor and only read afterwards."""

    def __init__(self, tree: InstanceTree, env: Environment, calm: frozenset[int]):
        self.tree = tree
        parsed = ParsedScripts()
        env = with_stored_strings(env, stored_strings(tree, parsed))
        self.env = env = with_compared_domains(env)
        self.manager = ExprManager()
        self.havoc_nodes: list[Instance] = []
        self._models: dict[int, NodeCompiler] = {}
        self._kinds: dict[str, NodeCompiler] = {}
        c = TickContext(self.manager, self._model, calm, skippable(tree))
        self.context = c
        self.scripts = ScriptCompiler(c, tree, env, parsed)
        c.scripts = self.scripts
        self._declare_environment()
        c.declare_tree(tree.root)
        self._tick()

    def restless(self) -> frozenset[int]:
        """The calm instances whose status after this tick may be RUNNING."""
        c = self.context
        running = c.S("RUNNING")
        return frozenset(uid for uid in c.calm
                         if not self.manager.eq(c.cur[NodeStatus(uid).name], running).is_false)

    def compilation(self, observations: tuple[Variable, ...]) -> "Compilation":
        observations = tuple(dict.fromkeys(observations))
        for observation in observations:
            if not isinstance(observation, OBSERVATIONS):
                raise ValueError(f"{observation} is not an observation")
        system, meanings = self._system(observations)
        return Compilation(self.tree, self.env, self.manager, tuple(self.havoc_nodes),
                           observations, system, VariableTable.of(meanings), self)

    # ---- building
    def _model(self, inst: Instance) -> NodeCompiler:
        model = self._models.get(inst.uid)
        if model is not None:
            return model
        node_id = inst.id
        node_type = None
        if inst.kind is not NodeKind.SUBTREE:
            document = self.tree.document
            node_type = nodes.resolve(node_id, document.format_version, document.models)
        if inst.kind is NodeKind.SUBTREE:
            model = SUBTREE
        elif node_type is not None and node_type.compiler is not None:
            model = self._kind_model(node_type)
        elif inst.children:
            model = self._havoc_control(inst)
        elif inst.kind in (NodeKind.ACTION, NodeKind.CONDITION):
            leaf = self.env.leaves.get(node_id)
            if leaf is None:
                self.havoc_nodes.append(inst)
                leaf = havoc_model(inst)
            model = ModelLeaf(leaf, self._outputs(inst, leaf))
        else:
            raise InputError(f"{node_id} ({inst.kind.value}) has no model in the compiler",
                             inst.node.location)
        self._models[inst.uid] = model
        return model

    def _kind_model(self, node_type: nodes.NodeType) -> NodeCompiler:
        """The compiler model of a registry kind, one per kind (timed ones take the tick
        period)."""
        model = self._kinds.get(node_type.id)
        if model is None:
            model = self._kinds[node_type.id] = node_type.node_compiler(self.env.tick_period_ms)
        return model

    def _havoc_control(self, inst: Instance) -> NodeCompiler:
        """A node with children and no known semantics (`controls.havoc`)."""
        if inst.id in self.env.leaves:
            raise InputError(f"{inst.id} has children, and the spec gives it a leaf model "
                             "(which would never tick them)", inst.node.location,
                             hint=f"remove [leaves.{inst.id}] from the spec: a node with "
                                  "children is checked as a havoc control")
        self.havoc_nodes.append(inst)
        return HAVOC_CONTROL

    def _outputs(self, inst: Instance, leaf) -> dict[str, tuple[str, object]]:
        """Output ports of a custom leaf: port -> (port text, value source or None)."""
        if self.env.leaves.get(inst.id) is leaf:
            outputs = {}
            for port, value in leaf.writes.items():
                text = inst.node.port(port)
                if text is not None:
                    outputs[port] = (text, value)
            return outputs
        declared = self.tree.document.models.get(inst.id)
        outputs = {}
        for port, text in inst.node.ports:
            direction = None
            if declared is not None:
                direction = next((p.direction for p in declared.ports if p.name == port), None)
            if direction in ("output", "inout") or (declared is None and remapped_key(port, text) is not None):
                outputs[port] = (text, None)
        return outputs

    def _declare_environment(self) -> None:
        c = self.context
        for name, var in self.env.world.items():
            sort = domain_sort(World(name).name, var.domain)
            c.state(World(name), sort, f"world variable {name}",
                    value_of(sort, var.initial), var.location)
        self.sensors_constrained = {name for name, s in self.env.sensors.items()
                                    if s.constraint is not None or s.initial is not None}
        if self.sensors_constrained:
            c.state(FirstTick(), BOOL, "no tick has happened yet", True)
        for name in sorted(self.sensors_constrained):
            sensor = self.env.sensors[name]
            if sensor.constraint is not None:
                sort = self.sensor_sort(name)
                c.state(PreviousSample(name), sort, f"previous sample of sensor {name}",
                        sort.values()[0], sensor.location)

    def sensor_sort(self, name: str) -> Sort:
        return domain_sort(SensorSample(name).name, self.env.sensors[name].domain)

    def _tick(self) -> None:
        c, m = self.context, self.manager
        for inst in self.tree.nodes:
            model = self._model(inst)
            if hasattr(model, "boundary"):
                model.boundary(c, inst)
        root = self.tree.root
        result = c.tick(root, m.TRUE)
        c.set_status(root, c.S("IDLE"), c.is_(result, "SUCCESS", "FAILURE"))
        self._root_result = result
        self._sensor_constraints()

    def _sensor_constraints(self) -> None:
        c, m = self.context, self.manager
        s = self.scripts
        first_tick = FirstTick().name
        for name in sorted(self.sensors_constrained):
            sensor = self.env.sensors[name]
            sample = s.read_sensor(name, m.TRUE, sensor.location)
            if sensor.initial is not None:
                initial = m.const(value_of(sample.sort, sensor.initial), sample.sort)
                c.require(m.implies(c.get(first_tick), m.eq(sample, initial)))
            if sensor.constraint is not None:
                s.previous = self._previous_sample
                holds = s.condition_source(0, sensor.constraint, m.TRUE)
                s.previous = None
                c.require(m.implies(m.not_(c.get(first_tick)), holds))
                c.cur[PreviousSample(name).name] = sample
        if self.sensors_constrained:
            c.cur[first_tick] = m.FALSE

    def _previous_sample(self, name: str, where: Location | None) -> Expr:
        var = PreviousSample(name).name
        if var not in self.context.state_vars:
            raise InputError(f"prev(sensor.{name}): sensor {name} has no constraint of its own",
                             where, hint="put the constraint on that sensor")
        return self.context.get(var)

    # ---- the system
    def _system(self, observations: tuple[Variable, ...]
                ) -> tuple[TransitionSystem, list[Variable]]:
        """The system declaring `observations`, and the descriptors of its variables."""
        c, m = self.context, self.manager
        state_vars = list(c.state_vars.values())
        meanings = [c.meanings[v.name] for v in state_vars]
        next_state = {v.name: c.cur[v.name] for v in state_vars}
        init = dict(c.init)
        constraints = list(c.constraints)
        if c.errors:
            flags = [(ErrorFlag(), "the last tick raised an error",
                      m.or_(*(site.condition for site in c.errors)))]
            for kind in self.error_kinds():
                flags.append((ErrorFlag(kind), f"the last tick raised a {kind} error",
                              m.ite_chain([(site.condition, m.const(site.kind == kind))
                                           for site in c.errors], m.FALSE)))
            for flag, label, next_expr in flags:
                state_vars.append(StateVar(flag.name, BOOL, label))
                meanings.append(flag)
                next_state[flag.name] = next_expr
                init[flag.name] = m.FALSE
            constraints.append(m.not_(m.var(ErrorFlag().name, BOOL)))
        for observation in observations:
            sort, label, next_expr, initial = self._observation(observation)
            state_vars.append(StateVar(observation.name, sort, label))
            meanings.append(observation)
            next_state[observation.name] = next_expr
            init[observation.name] = m.const(initial, sort)
        constraint = m.and_(*constraints)
        if self.env.run_model == "once":
            constraint = self._ending(state_vars, meanings, next_state, init, constraint)
        inputs = self._ordered_inputs({o.sensor for o in observations
                                       if isinstance(o, SensorObserved)})
        samples = {SensorSample(name).name: SensorSample(name) for name in self.env.sensors}
        meanings += [c.meanings.get(i.name) or samples[i.name] for i in inputs]
        system = TransitionSystem(m, tuple(state_vars), tuple(inputs), init, next_state,
                                  constraint)
        return system, meanings

    def _ending(self, state_vars: list[StateVar], meanings: list[Variable],
                next_state: dict, init: dict, constraint: Expr) -> Expr:
        """The run model "once": `ended` is set by the tick in which the root completes;
        after it nothing is ticked any more: statuses, memories, the blackboard and the
        world keep their values, no node is ticked, started, halted or returns, so that
        properties keep their infinite-run meaning over a finished run. Returns the
        constraint of a tick, which binds only ticks of a run that has not ended."""
        m = self.manager
        flag = RunEnded()
        ended = m.var(flag.name, BOOL)
        for var, meaning in zip(state_vars, meanings):
            next_state[var.name] = m.ite(ended, self._after_the_run(var, meaning),
                                         next_state[var.name])
        state_vars.append(StateVar(flag.name, BOOL, "the root has completed: the run is over"))
        meanings.append(flag)
        next_state[flag.name] = m.or_(ended, self.context.is_(self._root_result,
                                                              "SUCCESS", "FAILURE"))
        init[flag.name] = m.FALSE
        return m.or_(ended, constraint)

    def _after_the_run(self, var: StateVar, meaning: Variable) -> Expr:
        """The value of `var` (standing for `meaning`) once the run is over: no events,
        everything else kept."""
        m = self.manager
        if isinstance(meaning, NodeEvent):
            return m.FALSE
        if isinstance(meaning, NodeReturned):
            return m.const("NONE", RETURNED)
        return m.var(var.name, var.sort)

    def _observation(self, observation: Variable) -> tuple[Sort, str, Expr, object]:
        """(sort, label, next-state expression, initial value) of an observation."""
        m = self.manager
        if isinstance(observation, SensorObserved):
            sort = self.sensor_sort(observation.sensor)
            return (sort, f"sample of sensor {observation.sensor}",
                    m.var(observation.sample.name, sort), sort.values()[0])
        inst = self.tree.by_uid(observation.uid)
        ev = self.context.events[observation.uid]
        if isinstance(observation, NodeEvent):
            return BOOL, f"{inst.path} {observation.kind}", getattr(ev, observation.kind), False
        value = m.ite_chain([(m.eq(ev.returned, m.const(s, STATUS)), m.const(s, RETURNED))
                             for s in ("RUNNING", "SUCCESS", "FAILURE")],
                            m.const("SKIPPED", RETURNED))
        return (RETURNED, f"{inst.path} returned",
                m.ite(ev.ticked, value, m.const("NONE", RETURNED)), "NONE")

    def error_kinds(self) -> list[str]:
        """The kinds of the error sites, each once, when there are two or more (with one
        kind, `error` says it)."""
        kinds = list(dict.fromkeys(site.kind for site in self.context.errors))
        return kinds if len(kinds) > 1 else []

    def _ordered_inputs(self, observed: set[str]) -> list[InputVar]:
        """Leaf inputs in creation order, each sensor input right after the last input its
        guard reads (the guard: some leaf reading it is ticked). The guard is TRUE when the
        sensor is observed by a property (`observed`) or constrained, and when no such
        place exists: the guard reads the sample itself (a second read of the sensor is
        ticked only after a first one saw it), an earlier input's guard reads the sample,
        or sensors' guards read each other's samples in a cycle."""
        m = self.manager
        inputs = list(self.context.inputs)
        pending = {}
        for name in sorted(set(self.scripts.sensor_reads) | observed):
            sample = SensorSample(name)
            guard = self.scripts.sensor_reads.get(name, m.FALSE)
            if name in observed or name in self.sensors_constrained:
                guard = m.TRUE
            pending[sample.name] = InputVar(sample.name, self.sensor_sort(name),
                                            f"sample of sensor {name}", guard)
        while pending:
            placed = next((var for var, sample in pending.items()
                           if not {v.value for v in free_vars(sample.guard)} & set(pending)),
                          None)
            if placed is None:
                for sample in pending.values():
                    inputs.insert(0, _unguarded(sample, m))
                break
            inputs = _insert_after_guard(inputs, pending.pop(placed), m)
        return inputs


@dataclass(frozen=True)
class Compilation:
    """A compiled tree, frozen: `system` declares the state variables of the tree, the
    error flags and `observations`; `variables` says what each of its variables stands
    for. Atom constructors return expressions over its state variables (an observation's
    variable is in the system of a compilation `observing` it)."""

    tree: InstanceTree
    env: Environment
    manager: ExprManager
    havoc_nodes: tuple[Instance, ...]
    observations: tuple[Variable, ...]
    system: TransitionSystem
    variables: VariableTable
    _tick: _Tick = field(repr=False, compare=False)

    @property
    def context(self) -> TickContext:
        """The symbolic tick (events, constraints, declarations), read only."""
        return self._tick.context

    def observing(self, observations: Iterable[Variable]) -> "Compilation":
        """This compilation's tick with a system that also declares `observations`."""
        more = tuple(o for o in observations if o not in self.observations)
        return self._tick.compilation(self.observations + more) if more else self

    @cached_property
    def possible(self) -> VariableTable:
        """`variables` with every observation a property could ask for."""
        possible = [NodeEvent(inst.uid, kind) for inst in self.tree.nodes
                    for kind in EVENT_KINDS]
        possible += [NodeReturned(inst.uid) for inst in self.tree.nodes]
        possible += [SensorObserved(name) for name in self.env.sensors]
        return VariableTable.of(self.variables, possible)

    def needed_by(self, expressions: Iterable[Expr]) -> tuple[Variable, ...]:
        """The observations `expressions` read that this system does not declare, in
        the order their variables were first made (the order the atoms asked for them)."""
        mask = 0
        for expression in expressions:
            mask |= expression.support
        table = self.possible
        return tuple(table.possible[v.value] for v in self.manager.variables_of(mask)
                     if v.value in table.possible)

    def observation(self, observation: Variable) -> Expr:
        """The variable of an observation (`NodeEvent`, `NodeReturned`, `SensorObserved`)."""
        sort = self._tick._observation(observation)[0]
        return self.manager.var(observation.name, sort)

    # ---- atoms
    def status(self, inst: Instance) -> Expr:
        """The status of `inst` after the tick (IDLE, RUNNING, SUCCESS, FAILURE)."""
        return self.manager.var(NodeStatus(inst.uid).name, STATUS)

    def event(self, kind: str, inst: Instance) -> Expr:
        """Bool: `inst` was ticked / started (ticked while IDLE) / halted while RUNNING,
        in the last tick (the observation `NodeEvent`)."""
        return self.manager.var(NodeEvent(inst.uid, kind).name, BOOL)

    def returned(self, inst: Instance) -> Expr:
        """What `inst` returned in the last tick (sort RETURNED: NONE if not ticked; the
        observation `NodeReturned`)."""
        return self.manager.var(NodeReturned(inst.uid).name, RETURNED)

    def blackboard(self, key: str, scope: int = 0, location: Location | None = None) -> Expr:
        target = self._tick.scripts.resolve(scope, key.lstrip("@"), key.startswith("@"),
                                            location)
        if not isinstance(target, tuple):
            raise InputError(f"\"{key}\" is a literal in scope {scope}", location)
        var = Entry(*target).name
        if var not in self.context.state_vars:
            unused = self._unused_entry(target)
            if unused is not None:
                return unused
            raise InputError(f"no node of the tree uses the blackboard entry \"{key}\"",
                             location, hint="properties can only read entries the tree uses "
                                            "or that the spec's [blackboard] gives a value")
        return self.manager.var(var, self.context.state_vars[var].sort)

    def _unused_entry(self, target: tuple) -> Expr | None:
        """A root entry the spec sets before the first tick and no node of the tree
        touches keeps that value forever: the property reads it as a constant."""
        scope, name = target
        if scope != 0 or name not in self.env.blackboard:
            return None
        domain = self.env.blackboard_domains.get(name)
        if domain is None:
            return None
        sort = domain_sort(Entry(0, name).name, domain)
        return self.manager.const(value_of(sort, self.env.blackboard[name]), sort)

    def world(self, name: str, location: Location | None = None) -> Expr:
        var = self._tick.scripts.world(name, location)
        return self.manager.var(var, self.context.state_vars[var].sort)

    def sensor(self, name: str, location: Location | None = None) -> Expr:
        """The sample of sensor `name` in the last tick (the observation `SensorObserved`)."""
        if name not in self.env.sensors:
            raise InputError(f"unknown sensor \"{name}\"", location,
                             hint=f"declared: {', '.join(sorted(self.env.sensors)) or 'none'}")
        return self.observation(SensorObserved(name))

    def ended(self, location: Location | None = None) -> Expr:
        """Bool: the run is over (the root completed in this tick or before); only under
        the run model "once"."""
        if self.env.run_model != "once":
            raise InputError("`run.ended` needs the run model \"once\": under \"forever\" "
                             "the root restarts and the run never ends", location,
                             hint="set [run] model = \"once\" in the spec")
        return self.manager.var(RunEnded().name, BOOL)

    def error(self, kinds: tuple[str, ...] = ERROR_KINDS) -> Expr:
        """Bool: the last tick raised an error of one of `kinds` (FALSE when none can).
        A tick that raises ends the run: such a state has no successor."""
        if not self.context.errors:
            return self.manager.FALSE
        present = {site.kind for site in self.context.errors}
        if present <= set(kinds):
            return self.manager.var(ErrorFlag().name, BOOL)
        return self.manager.or_(*(self.manager.var(ErrorFlag(kind).name, BOOL)
                                  for kind in self._tick.error_kinds() if kind in kinds))

    @property
    def error_sites(self) -> list[ErrorSite]:
        """The error sites in tick order: the first whose condition holds in a tick is the
        error that tick raises (`error`: some did; `error.<kind>`: of that kind)."""
        return list(self.context.errors)

    def names_a_node(self, text: str) -> bool:
        """Some instance has `text` as its path, `name` attribute or display name."""
        return any(text in (i.path, i.node.name, i.name) for i in self.tree.nodes)

    def resolve_node(self, text: str, location: Location | None = None) -> Instance:
        """The instance a property names, by `name` attribute, display name, or path."""
        exact = [i for i in self.tree.nodes if i.path == text]
        if exact:
            return exact[0]
        named = [i for i in self.tree.nodes if i.node.name == text] or \
                [i for i in self.tree.nodes if i.name == text]
        if len(named) == 1:
            return named[0]
        if named:
            listed = ", ".join(f"{i.path} (line {i.node.location.line})" for i in named)
            raise InputError(f"\"{text}\" names {len(named)} nodes: {listed}", location,
                             hint="use the node's path to say which")
        candidates = ", ".join(sorted({i.name for i in self.tree.nodes})[:20])
        raise InputError(f"no node is called \"{text}\"", location,
                         hint=f"nodes: {candidates}")

    # ---- decoding
    def decode(self, state: Mapping[str, object]) -> dict:
        """A readable view of one state: statuses by uid, blackboard (by key, or
        "scope.key"), world, sensors observed, events and results by uid, the error flag."""
        view = {"status": {}, "blackboard": {}, "world": {}, "sensors": {}, "events": {}}
        for name, value in state.items():
            meaning = self.variables.meaning(name)
            if isinstance(meaning, NodeStatus):
                view["status"][meaning.uid] = value
            elif isinstance(meaning, Entry):
                view["blackboard"][meaning.suffix] = value
            elif isinstance(meaning, World):
                view["world"][meaning.world] = value
            elif isinstance(meaning, SensorObserved):
                view["sensors"][meaning.sensor] = value
            elif isinstance(meaning, NodeEvent):
                view["events"].setdefault(meaning.uid, {})[meaning.kind] = value
            elif isinstance(meaning, NodeReturned):
                view["events"].setdefault(meaning.uid, {})["returned"] = value
            elif meaning == ErrorFlag():
                view["error"] = value
        return view

    def choices(self, state: Mapping[str, object], inputs: Mapping[str, object]) -> dict:
        """The inputs of one tick, readable: sensor samples, the outcome chosen by each
        leaf instance (uid -> list, one per tick of that leaf in the tick, and the choices
        of a havoc control), havoc writes ("uid.port" -> value); each list in the order
        the inputs were created, which is the order the executor asks for them."""
        view = {"sensors": {}, "outcomes": {}, "writes": {}}
        order = {i.name: k for k, i in enumerate(self.system.inputs)}
        for name, value in sorted(inputs.items(), key=lambda item: order.get(item[0], -1)):
            meaning = self.variables.meaning(name)
            if isinstance(meaning, SensorSample):
                view["sensors"][meaning.sensor] = value
            elif isinstance(meaning, Choice):
                view["outcomes"].setdefault(meaning.uid, []).append(value)
            elif isinstance(meaning, PortWrite):
                view["writes"][f"{meaning.uid}.{meaning.port}"] = value
        return view


def _unguarded(sample: InputVar, m: ExprManager) -> InputVar:
    return InputVar(sample.name, sample.sort, sample.label, m.TRUE)


def _insert_after_guard(inputs: list[InputVar], sample: InputVar,
                        m: ExprManager) -> list[InputVar]:
    """`inputs` with `sample` right after the last input its guard reads; unguarded at the
    front when its guard reads the sample itself or an earlier input's guard reads it."""
    read = {v.value for v in free_vars(sample.guard)}
    after = max((k for k, i in enumerate(inputs) if i.name in read), default=-1)
    reads_sample = any(sample.name in {v.value for v in free_vars(i.guard)}
                       for i in inputs[:after + 1])
    if sample.name in read or reads_sample:
        return [_unguarded(sample, m)] + inputs
    return inputs[:after + 1] + [sample] + inputs[after + 1:]
