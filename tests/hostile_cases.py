"""Hostile and oversized inputs, generated: one family per category of issue 14.

`cases()` lists every case the hostile suite (`tests/test_hostile_suite.py`) runs; each
family also takes a size, so that `benchmarks/hostile.py` can grow an input until btverify
no longer answers within its limits. A case is a set of files (written by `write`, which
also makes FIFOs, symbolic-link loops and device links) and the btverify commands to run
on them, with their arguments relative to the case's directory.

    python -m tests.hostile_cases DIR     # writes every case under DIR, to try by hand
"""

from __future__ import annotations

import json
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable

FIFO = object()
"""A file content that makes the file a FIFO (named pipe) with no writer."""


@dataclass(frozen=True)
class Link:
    """A file content that makes the file a symbolic link to `target`."""

    target: str


@dataclass(frozen=True)
class Case:
    """`files`: name -> text, bytes, `FIFO` or `Link`. `commands`: btverify argument
    lists. `outputs`: the files the commands may write. `located`: an exit 2 must name
    a file:line:col (False where the problem is an option, not a file's content).
    `exits`: the exit codes every command must end with (None: any but 4). `trace`:
    for a case about a trace file, `TRACE_AT` is made by the suite (a real trace
    written by `check`, then passed through this edit, which returns the trace or the
    file's text), and `after` then replaces files (a tree edited since)."""

    category: str
    name: str
    files: dict[str, object]
    commands: tuple[tuple[str, ...], ...]
    outputs: tuple[str, ...] = ()
    located: bool = True
    timeout_s: float | None = None
    exits: tuple[int, ...] | None = None
    trace: Callable[[dict], dict | str] | None = None
    after: dict[str, str] = field(default_factory=dict)

    @property
    def ident(self) -> str:
        return f"{self.category}/{self.name}"


TREE = """<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence>
      <IsReady/>
      <Drive/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Condition ID="IsReady"/>
    <Action ID="Drive"/>
  </TreeNodesModel>
</root>
"""

SPEC = """tick_period_ms = 100
[world.moving]
type = "bool"
initial = false
[leaves.IsReady]
kind = "condition"
[leaves.Drive]
kind = "sync_action"
outcomes = ["SUCCESS", "FAILURE"]
on_success = "world.moving = true"
[property.never_moves]
sentence = "It never moves (false)."
formula = "G !world.moving"
[property.trivially]
sentence = "Always true."
formula = "G (world.moving || !world.moving)"
"""

TYPED_SPEC = SPEC + '[blackboard.x]\ntype = "int"\nrange = [0, 3]\ninitial = 0\n'
"""`SPEC` with the int entry `x` the trees of scripts and SetBlackboard write."""

SCENARIO = {"ticks": 3, "leaves": {"IsReady": {"kind": "condition", "returns": "SUCCESS"},
                                   "Drive": {"kind": "sync_action", "returns": "SUCCESS"}}}


def tree_file(body: str, extra: str = "", main: str = "Main") -> str:
    return (f'<root BTCPP_format="4" main_tree_to_execute="{main}">'
            f'<BehaviorTree ID="{main}">{body}</BehaviorTree>{extra}</root>\n')


def on_tree(category: str, name: str, xml: str | bytes, spec: str = SPEC,
            extra: dict[str, object] | None = None, timeout_s: float = 10) -> Case:
    """Every command that reads a tree, on the tree `xml`, each within `timeout_s`."""
    files = {"t.xml": xml, "t.toml": spec, "s.json": json.dumps(SCENARIO)}
    files.update(extra or {})
    limit = ("--timeout", str(timeout_s))
    return Case(category, name, files, (
        ("tree", "t.xml", *limit),
        ("lint", "t.xml", *limit),
        ("check", "t.xml", "--spec", "t.toml", *limit),
        ("run", "t.xml", "--scenario", "s.json", *limit),
        ("mutate", "t.xml", "--spec", "t.toml", "--limit", "2", "--workers", "1", *limit),
    ), timeout_s=timeout_s)


def on_spec(category: str, name: str, spec: str | bytes,
            extra: dict[str, object] | None = None, timeout_s: float = 10) -> Case:
    files = {"t.xml": TREE, "t.toml": spec}
    files.update(extra or {})
    limit = ("--timeout", str(timeout_s))
    return Case(category, name, files, (
        ("check", "t.xml", "--spec", "t.toml", *limit),
        ("lint", "t.xml", "--spec", "t.toml", *limit),
    ), timeout_s=timeout_s)


def on_scenario(category: str, name: str, scenario: str | bytes) -> Case:
    return Case(category, name, {"t.xml": TREE, "s.json": scenario},
                (("run", "t.xml", "--scenario", "s.json"),))


# -- 1. limits of the run ------------------------------------------------------------------


def bad_limits() -> list[Case]:
    cases = []
    for option, value in (("--timeout", "nan"), ("--timeout", "inf"), ("--timeout", "-1"),
                          ("--timeout", "0"), ("--max-memory", "nan"),
                          ("--max-memory", "-5G"), ("--max-memory", "1"),
                          ("--max-memory", "inf"), ("--max-states", "0"),
                          ("--max-states", "nan")):
        commands = [("check", "t.xml", "--spec", "t.toml", option, value)]
        if option != "--max-states":
            commands.append(("tree", "t.xml", option, value))
        cases.append(Case("limits", f"{option[2:]}={value}", {"t.xml": TREE, "t.toml": SPEC},
                          tuple(commands), located=False, exits=(2,)))
    return cases


def latched_sensors(count: int) -> dict[str, object]:
    """`count` actions in one Sequence, each latching a free sensor into a world
    variable in the same tick: 2^count successors of the first state, none alike, and a
    property over all of them (so no slice can drop one)."""
    leaves = "".join(f'<Latch{i}/>' for i in range(count))
    spec = "tick_period_ms = 100\n" + "".join(
        f'[sensors.s{i}]\ntype = "bool"\n[world.w{i}]\ntype = "bool"\ninitial = false\n'
        f'[leaves.Latch{i}]\nkind = "sync_action"\noutcomes = ["SUCCESS"]\n'
        f'on_success = "world.w{i} = sensor.s{i}"\n'
        for i in range(count))
    every = " && ".join(f"world.w{i}" for i in range(count))
    spec += f'[property.p]\nformula = "G !({every} && !world.w0)"\n'
    models = "".join(f'<Action ID="Latch{i}"/>' for i in range(count))
    return {"t.xml": tree_file(f"<Sequence>{leaves}</Sequence>",
                               f"<TreeNodesModel>{models}</TreeNodesModel>"),
            "t.toml": spec}


def sensors_in_one_tick(count: int, timeout_s: float = 5) -> Case:
    """`check --engine explicit --timeout` on `latched_sensors(count)`: UNKNOWN once the
    time is up."""
    return Case("limits", f"{count}-sensors-one-tick", latched_sensors(count),
                (("check", "t.xml", "--spec", "t.toml", "--engine", "explicit",
                  "--timeout", str(timeout_s)),), timeout_s=timeout_s)


def run_limits(count: int) -> list[Case]:
    """The run's limits on a search the explicit engine would take far longer over:
    each ends in UNKNOWN; `auto` decides it by the SMT engine (the property is
    1-inductive) while the explicit engine is still listing the first state's
    successors."""
    check = ("check", "t.xml", "--spec", "t.toml")
    explicit = check + ("--engine", "explicit")
    return [
        Case("limits", f"{count}-sensors-timeout-5", latched_sensors(count),
             (explicit + ("--timeout", "5"),), timeout_s=5, exits=(3,)),
        Case("limits", f"{count}-sensors-256M", latched_sensors(count),
             (explicit + ("--timeout", "20", "--max-memory", "256M"),), timeout_s=20,
             exits=(3,)),
        Case("limits", f"{count}-sensors-max-states-10", latched_sensors(count),
             (explicit + ("--max-states", "10", "--timeout", "20"),), timeout_s=20,
             exits=(3,)),
        Case("limits", f"{count}-sensors-auto", latched_sensors(count),
             (check + ("--timeout", "60"),), timeout_s=60, exits=(0,)),
    ]


# -- 2. size bounds ------------------------------------------------------------------------


def doubling_subtrees(levels: int) -> Case:
    trees = ['<BehaviorTree ID="T0"><AlwaysSuccess/></BehaviorTree>'] + [
        f'<BehaviorTree ID="T{i}"><Sequence><SubTree ID="T{i - 1}"/>'
        f'<SubTree ID="T{i - 1}"/></Sequence></BehaviorTree>' for i in range(1, levels + 1)]
    xml = f'<root BTCPP_format="4" main_tree_to_execute="T{levels}">{"".join(trees)}</root>'
    return on_tree("size", f"2^{levels}-instances", xml)


def deep_subtrees(trees: int, depth: int = 990) -> Case:
    parts = []
    for i in range(trees):
        inner = f'<SubTree ID="D{i + 1}"/>' if i < trees - 1 else "<AlwaysSuccess/>"
        parts.append(f'<BehaviorTree ID="D{i}">' + "<Inverter>" * depth + inner
                     + "</Inverter>" * depth + "</BehaviorTree>")
    xml = f'<root BTCPP_format="4" main_tree_to_execute="D0">{"".join(parts)}</root>'
    return on_tree("size", f"{trees}x{depth}-deep", xml)


def siblings(count: int) -> Case:
    return on_tree("size", f"{count}-siblings",
                   tree_file("<Sequence>" + "<AlwaysSuccess/>" * count + "</Sequence>"))


def attributes(count: int) -> Case:
    ports = " ".join(f'a{i}="1"' for i in range(count))
    return on_tree("size", f"{count}-attributes", tree_file(f"<AlwaysSuccess {ports}/>"))


def repairs(count: int) -> Case:
    """`count` bare `&` in one attribute (a node's name), each a tinyxml2 repair."""
    return on_tree("size", f"{count}-bare-ampersands",
                   tree_file(f'<AlwaysSuccess name="a {"&" * count}"/>'))


def script_statements(count: int) -> Case:
    return on_tree("size", f"{count}-statements",
                   tree_file(f'<Script code="{"x:=1;" * count}x:=2"/>'), spec=TYPED_SPEC)


def enum_values(count: int) -> Case:
    values = ", ".join(f'"v{i}"' for i in range(count))
    return on_spec("size", f"{count}-enum-values",
                   SPEC + f'[blackboard.mode]\ntype = "enum"\nvalues = [{values}]\n'
                   'initial = "v_none"\n')


def properties(count: int) -> Case:
    spec = SPEC + "".join(f'[property.p{i}]\nformula = "G true"\n' for i in range(count))
    return on_spec("size", f"{count}-properties", spec)


def import_chain(count: int) -> Case:
    files: dict[str, object] = {
        f"i{i}.toml": f'import = ["i{i + 1}.toml"]\n' for i in range(count)}
    files[f"i{count}.toml"] = "tick_period_ms = 100\n"
    return on_spec("size", f"{count}-imports", f'import = ["i0.toml"]\n' + SPEC,
                   extra=files)


def long_trace(steps: int) -> Case:
    """A trace file of `steps` ticks (made from a real one by the suite's fixture)."""
    return Case("size", f"long-trace-{steps}", {"t.xml": TREE, "t.toml": SPEC},
                (("show", TRACE_AT), ("replay", TRACE_AT)), trace=lengthened(steps))


# -- 3. numbers ----------------------------------------------------------------------------


def numbers(digits: int = 5000) -> list[Case]:
    big = "9" * digits
    bodies = {
        "repeat-digits": f'<Repeat num_cycles="{big}"><AlwaysSuccess/></Repeat>',
        "script-digits": f'<Script code="x := {big}"/>',
        "script-real-digits": f'<Script code="x := {big}.5"/>',
        "queue-digits": f'<LoopInt queue="{big};1" value="{{v}}"><AlwaysSuccess/></LoopInt>',
        "setblackboard-inf-into-int": '<Sequence><Script code="x := 1"/>'
                                      '<SetBlackboard output_key="x" value="inf"/></Sequence>',
        "setblackboard-nan-into-int": '<Sequence><Script code="x := 1"/>'
                                      '<SetBlackboard output_key="x" value="nan"/></Sequence>',
        "timeout-1e400": '<Timeout msec="1e400"><AlwaysSuccess/></Timeout>',
        "delay-int-overflow": '<Delay delay_msec="99999999999999999999"><AlwaysSuccess/></Delay>',
        "parallel-int-overflow": '<Parallel success_count="4294967297"><AlwaysSuccess/></Parallel>',
        "sleep-nan": '<Sleep msec="nan"/>',
        "precondition-digits": f'<AlwaysSuccess _skipIf="x == {big}"/>',
    }
    cases = [on_tree("numbers", name, tree_file(body), spec=TYPED_SPEC)
             for name, body in bodies.items()]
    for name, value in (("spec-digits", big), ("spec-past-int64", str(1 << 70))):
        cases.append(on_spec("numbers", name, SPEC + f"[blackboard.n]\ntype = \"int\"\n"
                             f"range = [0, 3]\ninitial = {value}\n"))
    cases.append(on_scenario("numbers", "scenario-digits",
                             '{"ticks": 2, "blackboard": {"n": ' + big + '}, "leaves": {}}'))
    return cases


# -- 4. huge but legal models --------------------------------------------------------------


def huge_models() -> list[Case]:
    bodies = {
        "repeat-1e8": '<Repeat num_cycles="100000000"><AlwaysSuccess/></Repeat>',
        "delay-1e10": '<Delay delay_msec="10000000000"><AlwaysSuccess/></Delay>',
    }
    cases = [on_tree("models", name, tree_file(body), timeout_s=5)
             for name, body in bodies.items()]
    running = SPEC.replace('kind = "sync_action"', 'kind = "async_action"\n'
                           'running = [1, 100000000]')
    cases.append(on_spec("models", "running-1e8", running, timeout_s=5))
    return cases


# -- 5. declared encodings -----------------------------------------------------------------


NOT_TEXT_ENCODINGS = ("rot13", "base64", "zlib", "hex", "bz2", "uu", "quopri", "undefined",
                      "punycode")


def encodings() -> list[Case]:
    return [on_tree("encodings", name,
                    f'<?xml version="1.0" encoding="{name}"?>\n{TREE}'.encode("ascii"))
            for name in NOT_TEXT_ENCODINGS]


# -- 6. odd outputs ------------------------------------------------------------------------


def odd_outputs() -> list[Case]:
    base = {"t.xml": TREE, "t.toml": SPEC}
    check = ("check", "t.xml", "--spec", "t.toml")
    return [
        Case("outputs", "output-fifo", {**base, "out": FIFO}, (check + ("--output", "out"),),
             located=False),
        Case("outputs", "output-device", {**base, "out": Link("/dev/zero")},
             (check + ("--output", "out"),), located=False),
        Case("outputs", "output-directory", {**base, "out/keep": ""},
             (check + ("--output", "out"),), located=False),
        Case("outputs", "output-in-missing-dir", base,
             (check + ("--output", "missing/report.txt"),), located=False),
        Case("outputs", "trace-dir-fifo", {**base, "traces": FIFO},
             (check + ("--trace-dir", "traces"),), located=False),
        Case("outputs", "trace-dir-under-a-file", {**base, "file": "x"},
             (check + ("--trace-dir", "file/traces"),), located=False),
    ]


# -- 7. wrong shapes -----------------------------------------------------------------------


def wrong_shapes() -> list[Case]:
    cases = []
    for name, table in (("int", "btverify = 5"), ("string", 'btverify = "x"'),
                        ("specs-int", "btverify = { specs = 3 }")):
        cases.append(Case("shapes", f"tool-btverify-{name}",
                          {"t.xml": TREE, "pyproject.toml": f"[tool]\n{table}\n"},
                          (("check", "t.xml"),)))
    cases.append(on_scenario("shapes", "scenario-duplicate-key",
                             '{"ticks": 2,\n "ticks": 3, "leaves": {}}'))
    cases.append(on_spec("shapes", "spec-is-binary", b"\x00\x01\x02"))
    return cases


# -- 8. files written safely, traces read safely ------------------------------------------


TRACE_AT = "sub/trace.json"
"""Where a trace case's trace is: one folder down, so that its tree (`../t.xml`) is
found only when replay resolves it against the trace file, not the working directory."""


def with_outcome(answers: object) -> Callable[[dict], dict]:
    """A trace edit: the first recorded leaf answer replaced by `answers`."""
    def edit(trace: dict) -> dict:
        choices = [dict(choice) for choice in trace["replay"]["choices"]]
        leaf = next(iter(choices[0]["outcomes"]))
        choices[0]["outcomes"] = {**choices[0]["outcomes"], leaf: answers}
        return {**trace, "replay": {**trace["replay"], "choices": choices}}
    return edit


def lengthened(steps: int) -> Callable[[dict], dict]:
    """A trace edit: its last step repeated up to `steps` ticks."""
    def edit(trace: dict) -> dict:
        last = trace["steps"][-1]
        return {**trace, "steps": trace["steps"] + [
            dict(last, tick=last["tick"] + k + 1) for k in range(steps - len(trace["steps"]))]}
    return edit


def unchanged(trace: dict) -> dict:
    return trace


def files_and_traces() -> list[Case]:
    base = {"t.xml": TREE, "t.toml": SPEC}
    check = ("check", "t.xml", "--spec", "t.toml", "--property", "never_moves")
    read = (("show", TRACE_AT), ("replay", TRACE_AT))
    kind_changed = TREE.replace('<Action ID="Drive"/>', '<Condition ID="Drive"/>')
    return [
        Case("files", "output-is-a-link-outside", {**base, "out.txt": Link("../outside.txt")},
             (check + ("--output", "out.txt"),), exits=(2,)),
        Case("files", "trace-file-is-a-link", {**base, "tr/never_moves.json": Link("../t.xml")},
             (check + ("--trace-dir", "tr"),), outputs=("tr",), exits=(2,)),
        Case("files", "trace-dir-is-new", base, (check + ("--trace-dir", "new/tr"),),
             outputs=("new", "new/tr", "new/tr/never_moves.json", "new/tr/never_moves.html",
                      "new/tr/never_moves.btlog"), exits=(1,)),
        Case("files", "replay-relative-to-the-trace", base, read, trace=unchanged,
             exits=(0,)),
        Case("files", "outcome-banana", base, read, trace=with_outcome("BANANA"), exits=(2,)),
        Case("files", "outcome-empty-list", base, read, trace=with_outcome([]), exits=(2,)),
        Case("files", "tree-changed-kind", base, read + (("replay", "--recorded", TRACE_AT),),
             trace=unchanged, after={"t.xml": kind_changed}),
        Case("files", "duplicate-key-in-trace", base, read,
             trace=lambda t: json.dumps(t)[:-1] + f', "version": {t["version"]}}}',
             exits=(2,)),
    ]


def logs_and_certificates() -> list[Case]:
    """`monitor` on logs that are not files or not logs, `certify` on folders that are
    not certificate folders."""
    base = {"t.xml": TREE, "t.toml": SPEC}
    monitor = ("monitor", "--spec", "t.toml", "--tree", "t.xml")
    return [
        Case("logs", "btlog-fifo", {**base, "l.btlog": FIFO}, (monitor + ("l.btlog",),),
             exits=(2,)),
        Case("logs", "btlog-device", {**base, "l.btlog": Link("/dev/zero")},
             (monitor + ("l.btlog",),), exits=(2,)),
        Case("logs", "btlog-garbage", {**base, "l.btlog": b"BTCPP4-FileLogger2\n\xff" * 999},
             (monitor + ("l.btlog",),), exits=(2,)),
        Case("logs", "mcap-directory", {**base, "d.mcap/keep": ""}, (monitor + ("d.mcap",),),
             exits=(2,)),
        Case("logs", "certify-fifo", {"p": FIFO}, (("certify", "p"),), located=False,
             exits=(2,)),
        Case("logs", "certify-foreign-manifest", {"c/a.json": '{"x": 1}'},
             (("certify", "c"),), located=False),
    ]


# -- 9. includes and terminal safety -------------------------------------------------------


def includes() -> list[Case]:
    def including(path: str) -> str:
        return tree_file("<AlwaysSuccess/>", f'<include path="{path}"/>')
    return [
        on_tree("includes", "dev-zero", including("zero.xml"),
                extra={"zero.xml": Link("/dev/zero")}),
        on_tree("includes", "fifo", including("pipe.xml"), extra={"pipe.xml": FIFO}),
        on_tree("includes", "directory", including("sub"), extra={"sub/keep": ""}),
        on_tree("includes", "symlink-loop", including("a.xml"),
                extra={"a.xml": Link("b.xml"), "b.xml": Link("a.xml")}),
        on_tree("includes", "self", including("t.xml")),
    ]


def terminal() -> list[Case]:
    escape = "\x1b[2J\x1b[31mred\u202egnp.exe"
    return [
        on_tree("terminal", "escape-in-node-name",
                tree_file(f'<AlwaysSuccess name="{escape}"/><Unknown/>')),
        on_tree("terminal", "escape-in-main-tree-name", tree_file("<Bad", main="x\x1b[31m")),
        Case("terminal", "escape-in-property-option", {"t.xml": TREE, "t.toml": SPEC},
             (("check", "t.xml", "--spec", "t.toml", "--property", escape),)),
        Case("terminal", "escape-in-file-name", {escape + ".xml": TREE},
             (("lint", escape + ".xml"), ("tree", escape + ".xml")), located=True),
    ]


# -- XML attacks (already refused; kept so that they stay refused) -------------------------


def xml_attacks() -> list[Case]:
    laughs = ('<?xml version="1.0"?>\n<!DOCTYPE l [<!ENTITY a "aaaaaaaaaa">'
              + "".join(f'<!ENTITY {chr(98 + i)} "' + f"&{chr(97 + i)};" * 10 + '">'
                        for i in range(8)) + ']>\n' + tree_file('<Say text="&i;"/>'))
    xxe = ('<?xml version="1.0"?>\n<!DOCTYPE r [<!ENTITY x SYSTEM "file:///etc/passwd">]>\n'
           + tree_file('<Say text="&x;"/>'))
    return [on_tree("xml", "billion-laughs", laughs), on_tree("xml", "external-entity", xxe),
            on_tree("xml", "nesting-100k", tree_file("<Inverter>" * 100_000
                                                    + "</Inverter>" * 100_000)),
            on_tree("xml", "nul-bytes", b'<root BTCPP_format="4">\x00</root>')]


FAMILIES: dict[str, Callable[[int], Case]] = {
    "instances (SubTree doubling levels)": doubling_subtrees,
    "depth (SubTrees of 990 Inverters)": deep_subtrees,
    "siblings": siblings,
    "attributes": attributes,
    "repair notes (bare &)": repairs,
    "script statements": script_statements,
    "enum values": enum_values,
    "properties": properties,
    "import chain": import_chain,
    "sensors read in one tick (check --engine explicit --timeout 5)": sensors_in_one_tick,
}
"""The families `benchmarks/hostile.py` grows, by the size each takes."""


def cases() -> list[Case]:
    """Every case of the hostile suite, at the sizes issue 14 reports."""
    return [
        *bad_limits(), *run_limits(22),
        doubling_subtrees(30), deep_subtrees(60), siblings(1_000_000 // 64),
        attributes(100_000), repairs(2_000_000), script_statements(10_000),
        enum_values(300_000), properties(2_000), import_chain(200), long_trace(100_000),
        *numbers(), *huge_models(), *encodings(), *odd_outputs(), *wrong_shapes(),
        *files_and_traces(), *logs_and_certificates(), *includes(), *terminal(), *xml_attacks(),
    ]


def write(case: Case, directory: Path) -> None:
    """Create the files of `case` under `directory`."""
    for name, content in case.files.items():
        path = directory / name
        path.parent.mkdir(parents=True, exist_ok=True)
        if content is FIFO:
            os.mkfifo(path)
        elif isinstance(content, Link):
            os.symlink(content.target, path)
        elif isinstance(content, bytes):
            path.write_bytes(content)
        else:
            path.write_text(content, encoding="utf-8")


if __name__ == "__main__":
    root = Path(sys.argv[1])
    for case in cases():
        target = root / case.category / case.name.replace("/", "_")
        target.mkdir(parents=True, exist_ok=True)
        write(case, target)
        print(target, *[" ".join(command) for command in case.commands], sep="\n  ")
