"""A port is declared by one class, `btverify.document.PortDeclaration`, whoever declares
it (a `<TreeNodesModel>`, the node registry, a spec's `behaves_as` node): the executor's
manifest and lint's declarations hold those same objects, not copies of other shapes."""

from __future__ import annotations

import dataclasses
import importlib
import pkgutil

import btverify
from btverify import nodes
from btverify.document import PortDeclaration
from btverify.executor import manifest_of
from btverify.expand import expand
from btverify.lint.context import LintContext
from btverify.loader import load

TREE = """<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <Repeat num_cycles="2"><Fetch item="{cup}"/></Repeat>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="Fetch"><input_port name="item" type="std::string"/></Action>
  </TreeNodesModel>
</root>
"""


def _dataclasses_of_the_package():
    for info in pkgutil.walk_packages(btverify.__path__, "btverify."):
        if info.name.endswith("__main__"):
            continue
        module = importlib.import_module(info.name)
        for value in vars(module).values():
            if isinstance(value, type) and dataclasses.is_dataclass(value) \
                    and value.__module__ == info.name:
                yield value


def test_no_other_class_describes_a_port():
    shaped_like_a_port = sorted(
        f"{cls.__module__}.{cls.__qualname__}" for cls in _dataclasses_of_the_package()
        if {"direction", "default"} <= {f.name for f in dataclasses.fields(cls)})
    assert shaped_like_a_port == ["btverify.document.PortDeclaration"]


def test_the_executor_and_lint_read_the_declarations_themselves(tmp_path):
    path = tmp_path / "tree.xml"
    path.write_text(TREE)
    document = load(str(path))
    tree = expand(document)
    by_id = {inst.id: inst for inst in tree.nodes}
    repeat = nodes.builtin("Repeat", 4)
    assert manifest_of(document, by_id["Repeat"])["num_cycles"] is repeat.port("num_cycles")
    model_port = document.models["Fetch"].ports[0]
    assert isinstance(model_port, PortDeclaration)
    assert manifest_of(document, by_id["Fetch"])["item"] is model_port
    context = LintContext(document)
    lint_sees = {node.id: context.declaration(node) for _, node in context.nodes()}
    assert lint_sees["Fetch"].port("item") is model_port
    assert lint_sees["Repeat"].port("num_cycles") is repeat.port("num_cycles")
