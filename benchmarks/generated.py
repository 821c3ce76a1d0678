"""Generated inputs of the engine benchmarks besides the families: long counters around
the patrol, the SHAPES trees at other tick rates, and large Sequence/Fallback trees.

* `counter_member(directory, kind, size)`: the family member N = 8, K = 0 with the route
  inside `Repeat num_cycles=size` ("repeat") or the navigation inside `Timeout
  msec=size*1000` at a 20 Hz tick ("timeout");
* `shapes_copy(directory, period_ms, longest)`: trees/ and properties/ copied with the
  tick period set to `period_ms` and every bounded action duration `[1, 2]` made
  `[1, longest]`;
* `large_tree(directory, nodes)`: a tree of about `nodes` nodes: Sequences and Fallbacks
  alternating by level, four children each, custom leaves (havoc: any outcome) below;
  `two_leaves(comp)` is its safety query: the first and the last leaf never run at once.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from benchmarks.family import spec_toml, tree_xml

ROOT = Path(__file__).resolve().parent.parent


def counter_member(directory: Path, kind: str, size: int) -> tuple[Path, Path]:
    directory.mkdir(parents=True, exist_ok=True)
    xml = tree_xml(8, 0)
    spec = spec_toml(0)
    if kind == "repeat":
        xml = xml.replace('<Sequence name="route">',
                          f'<Repeat num_cycles="{size}"><Sequence name="route">')
        xml = xml.replace("</Sequence>\n          </ForceFailure>",
                          "</Sequence></Repeat>\n          </ForceFailure>")
    else:
        xml = xml.replace('<ForceFailure name="navigation">',
                          f'<Timeout msec="{size * 1000}"><ForceFailure name="navigation">')
        xml = xml.replace("</ForceFailure>\n        </Parallel>",
                          "</ForceFailure></Timeout>\n        </Parallel>")
        spec = spec.replace("tick_period_ms = 100", "tick_period_ms = 50")
    tree, spec_path = directory / f"{kind}_{size}.xml", directory / f"{kind}_{size}.toml"
    tree.write_text(xml)
    spec_path.write_text(spec)
    return tree, spec_path


def shapes_copy(directory: Path, period_ms: int, longest: int) -> Path:
    """The copied repository layout's root (trees/ and properties/ under it)."""
    target = directory / f"shapes_{period_ms}"
    if target.exists():
        shutil.rmtree(target)
    shutil.copytree(ROOT / "trees", target / "trees")
    shutil.copytree(ROOT / "properties", target / "properties")
    nodes = target / "properties" / "ari_shapes_nodes.toml"
    text = nodes.read_text().replace("tick_period_ms = 500", f"tick_period_ms = {period_ms}")
    nodes.write_text(text.replace("running = [1, 2]", f"running = [1, {longest}]"))
    return target


def large_tree(directory: Path, nodes: int) -> tuple[Path, Path]:
    directory.mkdir(parents=True, exist_ok=True)
    counter = [0]

    def node(level: int, budget: int, indent: str) -> str:
        counter[0] += 1
        if budget <= 1:
            return f'{indent}<Leaf{counter[0] % 3} name="leaf_{counter[0]}"/>\n'
        kind = "Sequence" if level % 2 == 0 else "Fallback"
        share = (budget - 1) // 4
        parts = [node(level + 1, share + (1 if k < (budget - 1) % 4 else 0), indent + "  ")
                 for k in range(4)]
        return f'{indent}<{kind} name="n{counter[0]}">\n{"".join(parts)}{indent}</{kind}>\n'

    body = node(0, nodes, "    ")
    xml = (f'<root BTCPP_format="4" main_tree_to_execute="Large">\n'
           f'  <BehaviorTree ID="Large">\n{body}  </BehaviorTree>\n  <TreeNodesModel>\n'
           + "".join(f'    <Action ID="Leaf{k}"/>\n' for k in range(3))
           + "  </TreeNodesModel>\n</root>\n")
    tree, spec = directory / f"large_{nodes}.xml", directory / f"large_{nodes}.toml"
    tree.write_text(xml)
    spec.write_text("tick_period_ms = 100\n" + "".join(
        f'\n[leaves.Leaf{k}]\nkind = "async_action"\nrunning = [1, "inf"]\n'
        f'outcomes = ["SUCCESS", "FAILURE"]\n' for k in range(3)))
    return tree, spec


def two_leaves(comp):
    from btverify.compiler.context import STATUS
    from btverify.engines import SafetyQuery
    m = comp.manager
    leaves = [inst for inst in comp.tree.nodes if not inst.children]
    running = [m.eq(comp.status(leaf), m.const("RUNNING", STATUS))
               for leaf in (leaves[0], leaves[-1])]
    return SafetyQuery(comp.system, m.and_(*running))
