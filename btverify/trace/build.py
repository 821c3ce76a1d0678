"""Building the `Trace` of an engine's counterexample on a compiled tree."""

from __future__ import annotations

from btverify.compiler.variables import NodeStatus, SensorObserved
from btverify.document import Location
from btverify.ir.expr import evaluate
from btverify.ir.system import default_value
from btverify.trace.model import (
    InstanceRef, NodeRef, SourceFile, Trace, TraceStep, Variable, sha256,
)
from btverify.userfile import read_bytes

def build_trace(compilation, result, translation, nodes, *, property_name: str,
                formula: str, tree_path: str, spec_path: str) -> Trace:
    """The `Trace` of a VIOLATED engine result on `compilation`.

    Shown: the statuses of `nodes` (the property's) and of every leaf whose status
    changes, every observation the property reads, the world and blackboard variables
    that change, the error flag when it rises, and the inputs that mattered (an input
    the engine did not report, or whose guard is false in a tick, is shown as `-`).
    Monitor variables and node memories are left out of the table; the whole state is
    recorded for replay. The tree, its includes, the spec and its imports are read
    again and carried with their hashes (`Trace.sources`).
    """
    system = translation.query.system
    hidden = set(translation.monitor_names)
    initial = {k: v for k, v in result.trace_init.items() if k not in hidden}
    steps: list[TraceStep] = []
    before = dict(result.trace_init)
    for index, step in enumerate(result.trace):
        chosen = {i.name: step.inputs.get(i.name, default_value(i.sort))
                  for i in system.inputs}
        known = {**before, **chosen}
        inputs = {i.name: (step.inputs[i.name]
                           if i.name in step.inputs and evaluate(i.guard, known) else None)
                  for i in system.inputs}
        state = {k: v for k, v in step.state.items() if k not in hidden}
        steps.append(TraceStep(index + 1, inputs, state))
        before = dict(step.state)
    variables = _shown(compilation, system, hidden, initial, steps, nodes)
    choices = []
    before = dict(result.trace_init)
    for step in result.trace:
        choices.append(_json_keys(compilation.choices(before, step.inputs)))
        before = dict(step.state)
    return Trace(
        property=property_name, formula=formula, tree=tree_path, spec=spec_path,
        main_tree=compilation.tree.main_tree, kind=translation.kind, initial=initial,
        steps=tuple(steps), variables=tuple(variables),
        nodes=tuple(node_ref(inst) for inst in nodes), loop_start=result.loop_start,
        replay={"choices": choices,
                "havoc": sorted({inst.id for inst in compilation.havoc_nodes})},
        sources=sources_of(compilation.tree.document, compilation.env),
        instances=instances_of(compilation.tree), meanings=_meanings(compilation, steps))


def _meanings(compilation, steps) -> dict:
    """name -> descriptor of every state name the trace records."""
    table = compilation.possible
    return {name: table.meaning(name) for step in steps for name in step.state
            if table.meaning(name) is not None}


def instances_of(tree) -> tuple[InstanceRef, ...]:
    """Every instance of `tree`, parents before children."""
    refs = []
    for inst in tree.nodes:
        for child in inst.children:
            refs.append((child.uid, inst.uid))
    parent = dict(refs)
    return tuple(InstanceRef(inst.uid, parent.get(inst.uid, 0), inst.path, inst.id,
                             inst.node.name or "", inst.kind.value, inst.node.location,
                             tuple(inst.node.ports))
                 for inst in tree.nodes)


def _shown(compilation, system, hidden, initial, steps, nodes) -> list[Variable]:
    relevant = {NodeStatus(inst.uid) for inst in nodes}
    leaves = {NodeStatus(inst.uid) for inst in compilation.tree.nodes if not inst.children}
    observations = set(compilation.observations)
    variables, observed = [], set()
    for var in system.state_vars:
        meaning = compilation.variables.meaning(var.name)
        group = meaning.group if meaning is not None else None
        if group is None or var.name in hidden:
            continue
        changes = any(s.state.get(var.name) != initial.get(var.name) for s in steps)
        if (meaning in relevant or meaning in observations
                or (changes and (group in ("world", "blackboard", "error")
                                 or meaning in leaves))):
            variables.append(Variable(var.name, var.label or var.name, group))
            if isinstance(meaning, SensorObserved):
                observed.add(meaning.sample.name)
    for var in system.inputs:
        if var.name in observed:  # a sensor sample the property reads: shown once
            continue
        if any(s.inputs.get(var.name) is not None for s in steps):
            variables.append(Variable(var.name, var.label or var.name, "input"))
    return variables


def sources_of(document, env) -> tuple[SourceFile, ...]:
    """The files a check read: the tree and its includes, the spec and its imports."""
    files = [("tree" if path == document.path else "include", path)
             for path in (document.files or (document.path,))]
    files += [("spec" if path == env.path else "import", path)
              for path in (env.files or (env.path,))]
    sources = []
    for role, path in files:
        content = read_bytes(path, "source file")
        sources.append(SourceFile(role, path, content, sha256(content)))
    return tuple(sources)


def _json_keys(value):
    if isinstance(value, dict):
        return {str(k): _json_keys(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_keys(v) for v in value]
    return value


def node_ref(inst) -> NodeRef:
    """The `NodeRef` of an instance, with its XML line."""
    return NodeRef(inst.path, inst.id, inst.node.location, source_line(inst.node.location))


def source_line(location: Location) -> str:
    """The text of the line `location` points at ("" when the file cannot be read)."""
    try:
        with open(location.file, encoding="utf-8", errors="replace") as handle:
            for number, line in enumerate(handle, 1):
                if number == location.line:
                    return line.strip()
    except OSError:
        return ""
    return ""
