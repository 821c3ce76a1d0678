"""Compile an instantiated tree and its environment into a transition system.

`compile_tree(tree, env)` runs one root tick (`tickExactlyOnce`) symbolically
(`btverify.compiler.context`): first the timer boundary (every pending Delay, Timeout,
Sleep timer advances; a due Timeout halts its child), then `executeTick` of the root, and
when the root completes, only the root is reset to IDLE (SEMANTICS.md §1.1). Node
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

`Compilation` is what consumers use: the system (`system`, rebuilt as observation
variables are added), the atoms of the property language as expressions over state
variables, and decoding of engine states and inputs into readable views.
"""

from __future__ import annotations

from typing import Mapping

from btverify import nodes
from btverify.compiler.actions.models import ModelLeaf, havoc_model
from btverify.compiler.compared import with_compared_domains
from btverify.compiler.context import (
    ERROR_KINDS, RETURNED, STATUS, ErrorSite, NodeCompiler, TickContext,
)
from btverify.compiler.controls.havoc import HAVOC_CONTROL
from btverify.compiler.decorators.subtree import SUBTREE
from btverify.compiler.domains import domain_sort, value_of
from btverify.compiler.scripts import ScriptCompiler
from btverify.document import Document, Location, NodeKind
from btverify.errors import InputError
from btverify.instance import Instance, InstanceTree
from btverify.ir.expr import BOOL, Expr, ExprManager, free_vars
from btverify.ir.system import InputVar, StateVar, TransitionSystem
from btverify.spec.model import Environment


EVENT_KINDS = ("ticked", "started", "halted")
ERROR = "error"
ENDED = "ended"


def error_of_kind(kind: str) -> str:
    """The state variable saying that the last tick raised an error of `kind`."""
    return f"{ERROR}.{kind}"


def has_semantics(node_id: str, document: Document) -> bool:
    """Whether the compiler models the node kind `node_id` of `document` exactly (else
    a node of that ID is havoc: a leaf with any outcome unless the spec models it, a
    node with children a havoc control)."""
    node_type = nodes.resolve(node_id, document.format_version, document.models)
    return node_type is not None and node_type.compiler is not None


def compile_tree(tree: InstanceTree, env: Environment) -> "Compilation":
    """The transition system of `tree` in `env`; InputError for what cannot be compiled."""
    return Compilation(tree, env)


class Compilation:
    """A compiled tree. Atom constructors return expressions over state variables of
    `system`; the observation variables they need are added on first use."""

    def __init__(self, tree: InstanceTree, env: Environment):
        self.tree = tree
        self.env = env = with_compared_domains(env)
        self.manager = ExprManager()
        self.havoc_nodes: list[Instance] = []
        self._models: dict[int, NodeCompiler] = {}
        self._kinds: dict[str, NodeCompiler] = {}
        c = TickContext(self.manager, self._model)
        self.context = c
        self.scripts = ScriptCompiler(c, tree, env)
        c.scripts = self.scripts
        self._observations: dict[str, tuple[StateVar, Expr, Expr]] = {}
        self._observed_sensors: set[str] = set()
        self._system: TransitionSystem | None = None
        self._declare_environment()
        c.declare_tree(tree.root)
        self._tick()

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
            if direction in ("output", "inout") or (declared is None and "{" in text):
                outputs[port] = (text, None)
        return outputs

    def _declare_environment(self) -> None:
        c = self.context
        for name, var in self.env.world.items():
            sort = domain_sort(f"world.{name}", var.domain)
            c.state(f"world.{name}", sort, f"world variable {name}",
                    value_of(sort, var.initial), var.location)
        self._sensors_constrained = {name for name, s in self.env.sensors.items()
                                     if s.constraint is not None or s.initial is not None}
        if self._sensors_constrained:
            c.state("first_tick", BOOL, "no tick has happened yet", True)
        for name in sorted(self._sensors_constrained):
            sensor = self.env.sensors[name]
            if sensor.constraint is not None:
                sort = domain_sort(f"sensor.{name}", sensor.domain)
                c.state(f"prev.sensor.{name}", sort, f"previous sample of sensor {name}",
                        sort.values()[0], sensor.location)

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
        for name in sorted(self._sensors_constrained):
            sensor = self.env.sensors[name]
            sample = s.read_sensor(name, m.TRUE, sensor.location)
            if sensor.initial is not None:
                initial = m.const(value_of(sample.sort, sensor.initial), sample.sort)
                c.require(m.implies(c.get("first_tick"), m.eq(sample, initial)))
            if sensor.constraint is not None:
                s.previous = self._previous_sample
                holds = s.condition(0, sensor.constraint.text, m.TRUE, sensor.constraint.location)
                s.previous = None
                c.require(m.implies(m.not_(c.get("first_tick")), holds))
                c.cur[f"prev.sensor.{name}"] = sample
        if self._sensors_constrained:
            c.cur["first_tick"] = m.FALSE

    def _previous_sample(self, name: str, where: Location | None) -> Expr:
        var = f"prev.sensor.{name}"
        if var not in self.context.state_vars:
            raise InputError(f"prev(sensor.{name}): sensor {name} has no constraint of its own",
                             where, hint="put the constraint on that sensor")
        return self.context.get(var)

    # ---- the system
    @property
    def system(self) -> TransitionSystem:
        if self._system is None:
            self._system = self._build()
        return self._system

    def _build(self) -> TransitionSystem:
        c, m = self.context, self.manager
        state_vars = list(c.state_vars.values())
        next_state = {v.name: c.cur[v.name] for v in state_vars}
        init = dict(c.init)
        constraints = list(c.constraints)
        if c.errors:
            state_vars.append(StateVar(ERROR, BOOL, "the last tick raised an error"))
            next_state[ERROR] = m.or_(*(site.condition for site in c.errors))
            init[ERROR] = m.FALSE
            for kind in self._error_kinds():
                name = error_of_kind(kind)
                state_vars.append(StateVar(name, BOOL, f"the last tick raised a {kind} error"))
                next_state[name] = m.ite_chain(
                    [(site.condition, m.const(site.kind == kind)) for site in c.errors],
                    m.FALSE)
                init[name] = m.FALSE
            constraints.append(m.not_(m.var(ERROR, BOOL)))
        for var, next_expr, init_expr in self._observations.values():
            state_vars.append(var)
            next_state[var.name] = next_expr
            init[var.name] = init_expr
        inputs = self._ordered_inputs()
        constraint = m.and_(*constraints)
        if self.env.run_model == "once":
            constraint = self._ending(state_vars, next_state, init, constraint)
        return TransitionSystem(m, tuple(state_vars), tuple(inputs), init, next_state,
                                constraint)

    def _ending(self, state_vars: list[StateVar], next_state: dict, init: dict,
                constraint: Expr) -> Expr:
        """The run model "once": `ended` is set by the tick in which the root completes;
        after it nothing is ticked any more: statuses, memories, the blackboard and the
        world keep their values, no node is ticked, started, halted or returns, so that
        properties keep their infinite-run meaning over a finished run. Returns the
        constraint of a tick, which binds only ticks of a run that has not ended."""
        m = self.manager
        ended = m.var(ENDED, BOOL)
        for var in state_vars:
            next_state[var.name] = m.ite(ended, self._after_the_run(var),
                                         next_state[var.name])
        state_vars.append(StateVar(ENDED, BOOL, "the root has completed: the run is over"))
        next_state[ENDED] = m.or_(ended, self.context.is_(self._root_result,
                                                           "SUCCESS", "FAILURE"))
        init[ENDED] = m.FALSE
        return m.or_(ended, constraint)

    def _after_the_run(self, var: StateVar) -> Expr:
        """The value of `var` once the run is over: no events, everything else kept."""
        m = self.manager
        kind = var.name.split(".")[1] if var.name.startswith("obs.") else None
        if kind in EVENT_KINDS:
            return m.FALSE
        if kind == "returned":
            return m.const("NONE", RETURNED)
        return m.var(var.name, var.sort)

    def _error_kinds(self) -> list[str]:
        """The kinds of the error sites, each once, when there are two or more (with one
        kind, `error` says it)."""
        kinds = list(dict.fromkeys(site.kind for site in self.context.errors))
        return kinds if len(kinds) > 1 else []

    def _ordered_inputs(self) -> list[InputVar]:
        """Leaf inputs in creation order, each sensor input right after the last input its
        guard reads (the guard: some leaf reading it is ticked). The guard is TRUE when the
        sensor is observed by a property or constrained, and when no such place exists: the
        guard reads the sample itself (a second read of the sensor is ticked only after a
        first one saw it), an earlier input's guard reads the sample, or sensors' guards
        read each other's samples in a cycle."""
        m = self.manager
        inputs = list(self.context.inputs)
        pending = {}
        for name in sorted(self.scripts.sensor_reads):
            sensor = self.env.sensors[name]
            var = f"sensor.{name}"
            guard = self.scripts.sensor_reads[name]
            if name in self._observed_sensors or name in self._sensors_constrained:
                guard = m.TRUE
            pending[var] = (InputVar(var, domain_sort(var, sensor.domain),
                                     f"sample of sensor {name}", guard))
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

    def _observe(self, name: str, sort, label: str, next_expr: Expr, init) -> Expr:
        if name not in self._observations:
            var = StateVar(name, sort, label)
            self._observations[name] = (var, next_expr, self.manager.const(init, sort))
            self._system = None
        return self.manager.var(name, sort)

    # ---- atoms
    def status(self, inst: Instance) -> Expr:
        """The status of `inst` after the tick (IDLE, RUNNING, SUCCESS, FAILURE)."""
        return self.manager.var(f"status.{inst.uid}", STATUS)

    def event(self, kind: str, inst: Instance) -> Expr:
        """Bool: `inst` was ticked / started (ticked while IDLE) / halted while RUNNING,
        in the last tick."""
        if kind not in EVENT_KINDS:
            raise ValueError(f"unknown event {kind!r}; events: {', '.join(EVENT_KINDS)}")
        ev = self.context.events[inst.uid]
        return self._observe(f"obs.{kind}.{inst.uid}", BOOL, f"{inst.path} {kind}",
                             getattr(ev, kind), False)

    def returned(self, inst: Instance) -> Expr:
        """What `inst` returned in the last tick (sort RETURNED: NONE if not ticked)."""
        m = self.manager
        ev = self.context.events[inst.uid]
        value = m.ite_chain([(m.eq(ev.returned, m.const(s, STATUS)), m.const(s, RETURNED))
                             for s in ("RUNNING", "SUCCESS", "FAILURE")],
                            m.const("SKIPPED", RETURNED))
        return self._observe(f"obs.returned.{inst.uid}", RETURNED, f"{inst.path} returned",
                             m.ite(ev.ticked, value, m.const("NONE", RETURNED)), "NONE")

    def blackboard(self, key: str, scope: int = 0, location: Location | None = None) -> Expr:
        target = self.scripts.resolve(scope, key.lstrip("@"), key.startswith("@"), location)
        if not isinstance(target, tuple):
            raise InputError(f"\"{key}\" is a literal in scope {scope}", location)
        var = f"bb.{target[1]}" if target[0] == 0 else f"bb.{target[0]}.{target[1]}"
        if var not in self.context.state_vars:
            unused = self._unused_entry(target, key)
            if unused is not None:
                return unused
            raise InputError(f"no node of the tree uses the blackboard entry \"{key}\"",
                             location, hint="properties can only read entries the tree uses "
                                            "or that the spec's [blackboard] gives a value")
        return self.manager.var(var, self.context.state_vars[var].sort)

    def _unused_entry(self, target: tuple, key: str) -> Expr | None:
        """A root entry the spec sets before the first tick and no node of the tree
        touches keeps that value forever: the property reads it as a constant."""
        scope, name = target
        if scope != 0 or name not in self.env.blackboard:
            return None
        domain = self.env.blackboard_domains.get(name)
        if domain is None:
            return None
        sort = domain_sort(f"bb.{name}", domain)
        return self.manager.const(value_of(sort, self.env.blackboard[name]), sort)

    def world(self, name: str, location: Location | None = None) -> Expr:
        var = self.scripts.world(name, location)
        return self.manager.var(var, self.context.state_vars[var].sort)

    def sensor(self, name: str, location: Location | None = None) -> Expr:
        """The sample of sensor `name` in the last tick."""
        sensor = self.env.sensors.get(name)
        if sensor is None:
            raise InputError(f"unknown sensor \"{name}\"", location,
                             hint=f"declared: {', '.join(sorted(self.env.sensors)) or 'none'}")
        sort = domain_sort(f"sensor.{name}", sensor.domain)
        self.scripts.read_sensor(name, self.manager.FALSE, location)
        self._observed_sensors.add(name)
        return self._observe(f"obs.sensor.{name}", sort, f"sample of sensor {name}",
                             self.manager.var(f"sensor.{name}", sort), sort.values()[0])

    def ended(self, location: Location | None = None) -> Expr:
        """Bool: the run is over (the root completed in this tick or before); only under
        the run model "once"."""
        if self.env.run_model != "once":
            raise InputError("`run.ended` needs the run model \"once\": under \"forever\" "
                             "the root restarts and the run never ends", location,
                             hint="set [run] model = \"once\" in the spec")
        return self.manager.var(ENDED, BOOL)

    def error(self, kinds: tuple[str, ...] = ERROR_KINDS) -> Expr:
        """Bool: the last tick raised an error of one of `kinds` (FALSE when none can).
        A tick that raises ends the run: such a state has no successor."""
        if not self.context.errors:
            return self.manager.FALSE
        present = {site.kind for site in self.context.errors}
        if present <= set(kinds):
            return self.manager.var(ERROR, BOOL)
        return self.manager.or_(*(self.manager.var(error_of_kind(kind), BOOL)
                                  for kind in self._error_kinds() if kind in kinds))

    @property
    def error_sites(self) -> list[ErrorSite]:
        """The error sites in tick order: the first whose condition holds in a tick is the
        error that tick raises (`error`: some did; `error.<kind>`: of that kind)."""
        return list(self.context.errors)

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
        """A readable view of one state: statuses by uid, blackboard, world, sensors
        observed, events, the error flag."""
        view = {"status": {}, "blackboard": {}, "world": {}, "sensors": {}, "events": {}}
        for name, value in state.items():
            head, _, rest = name.partition(".")
            if head == "status":
                view["status"][int(rest)] = value
            elif head == "bb":
                view["blackboard"][rest] = value
            elif head == "world":
                view["world"][rest] = value
            elif head == "obs":
                kind, _, what = rest.partition(".")
                if kind == "sensor":
                    view["sensors"][what] = value
                else:
                    view["events"].setdefault(int(what), {})[kind] = value
            elif name == "error":
                view["error"] = value
        return view

    def choices(self, state: Mapping[str, object], inputs: Mapping[str, object]) -> dict:
        """The inputs of one tick, readable: sensor samples, the outcome chosen by each
        leaf instance (uid -> list, one per tick of that leaf in the tick, and the choices
        of a havoc control), havoc writes; each list in the order the inputs were
        created, which is the order the executor asks for them."""
        view = {"sensors": {}, "outcomes": {}, "writes": {}}
        order = {i.name: k for k, i in enumerate(self.system.inputs)}
        for name, value in sorted(inputs.items(), key=lambda item: order.get(item[0], -1)):
            head, _, rest = name.partition(".")
            if head == "sensor":
                view["sensors"][rest] = value
            elif head == "choice":
                view["outcomes"].setdefault(int(rest.split("#")[0]), []).append(value)
            elif head == "write":
                view["writes"][rest.split("#")[0]] = value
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
