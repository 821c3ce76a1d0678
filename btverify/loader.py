"""`load(path) -> Document`: a BehaviorTree.CPP XML file, with everything it includes.

What is read, following BT.CPP 4.8 `src/xml_parsing.cpp` (and 3.8 where v3 differs):

* `<root BTCPP_format=".." main_tree_to_execute="..">`; the format version comes from the
  attribute, else it is inferred from what the file uses (v3-only node IDs and ports,
  v3 SubTree attributes, or v4-only IDs, pre/post conditions, `_autoremap`; a file with
  no evidence either way is read as v4 when it has no `main_tree_to_execute`, as v3
  otherwise), and a `Note(rule="format-inferred")` says so; `force_version` overrides both;
* `<include path=".."/>`, relative to the including file, loaded in place (cycles and
  missing files are `InputError`s at the include; `ros_pkg` cannot be resolved outside
  ROS and is skipped with a warning note);
* `<BehaviorTree ID>`: compact (`<Sequence>`, `<MoveTo>`) and explicit
  (`<Control ID="Sequence">`, `<Action ID=..>`, `<Condition ID>`, `<Decorator ID>`,
  `<SubTree ID>`) notations become the same `Node`; attributes are split into ports,
  conditions and metadata as `btverify.document` describes (a port name starts with a
  letter, `IsAllowedPortName` in `basic_types.cpp`);
* `<TreeNodesModel>` in its Groot 1 and Groot2 forms, SubTree models included, and Groot2
  `.btproj` project files (a `<root>` with includes and models);
* what `btverify.project.TreeSources` adds (`--models`, `--search-path`, or the
  `[tool.btverify]` table above the tree): the `<TreeNodesModel>` of each palette file,
  for the IDs the tree's own files do not declare; then, while a SubTree names a tree
  that no loaded file defines, the first file of the search path (folders in order,
  `*.xml` files in name order, not recursing) that defines it, loaded as an include
  (`MAX_SEARCH_FILES` files at most; a file there that cannot be read is skipped with a
  warning note).

Nothing here recurses over element depth. Structural problems that BT.CPP rejects but a
user can still want linted (a `<BehaviorTree>` with no child, several trees and no
`main_tree_to_execute`) are data for lint, not exceptions.
"""

from __future__ import annotations

import os
from pathlib import Path
from types import MappingProxyType

from lxml import etree

from btverify import catalogue
from btverify.document import (CONDITION_ATTRIBUTES, Document, Location, Node, NodeKind,
                               NodeModel, Note, PortDeclaration, TreeDef)
from btverify.errors import InputError
from btverify.project import TreeSources, settings_for
from btverify.xmlsafe import ParsedXml, parse_file

EXPLICIT_TAGS = {
    "Action": NodeKind.ACTION,
    "Condition": NodeKind.CONDITION,
    "Control": NodeKind.CONTROL,
    "Decorator": NodeKind.DECORATOR,
    "SubTree": NodeKind.SUBTREE,
}
"""Element names of the explicit notation: the kind is the tag, the ID an attribute."""

V3_SUBTREE_TAGS = {"SubTreePlus": NodeKind.SUBTREE}
"""BT.CPP 3.8's second SubTree element; it names the tree in `ID` like `<SubTree>`."""

V3_SUBTREE_ATTRIBUTES = ("__shared_blackboard", "__autoremap")
"""BT.CPP 3.8 SubTree/SubTreePlus remapping switches; ports of the SubTree in v3 files."""

PORT_ELEMENTS = {"input_port": "input", "output_port": "output", "inout_port": "inout"}

MAX_SEARCH_FILES = 10_000
"""Most `*.xml` files the search path may hold, all folders together."""


def load(path: str | os.PathLike, force_version: int | None = None,
         sources: TreeSources | None = None) -> Document:
    """Load `path`, its includes, and what `sources` adds (None: the `[tool.btverify]`
    settings above the tree, `btverify.project`). Bad input raises `InputError`
    (file:line:col)."""
    if force_version not in (None, 3, 4):
        raise InputError(f"unknown format version {force_version!r}; expected 3 or 4")
    if sources is None:
        sources = settings_for(os.fspath(path)).sources
    return _Loader(force_version, sources).document(Path(path))


def recorded_sources(files: list[str]) -> TreeSources:
    """The sources that load a tree again from the other files it was read from
    (`Document.files` but the tree's own, e.g. the copies a trace carries): a file
    without `<BehaviorTree>` is a palette, the folders of the others are the search
    path (includes among them load as includes, whatever the search path says)."""
    models, folders = [], []
    for path in files:
        root = parse_file(Path(path)).root
        if any(isinstance(c.tag, str) and c.tag == "BehaviorTree" for c in root):
            folders.append(os.path.dirname(path) or ".")
        elif any(isinstance(c.tag, str) and c.tag == "TreeNodesModel" for c in root):
            models.append(path)
    return TreeSources(tuple(models), tuple(dict.fromkeys(folders)))


class _Loader:
    """Loads one document: the root file, then its includes depth-first in place, then
    the palettes and the search path's files of its `TreeSources`."""

    def __init__(self, force_version: int | None, sources: TreeSources = TreeSources()):
        self.force_version = force_version
        self.sources = sources
        self.trees: dict[str, TreeDef] = {}
        self.models: dict[str, NodeModel] = {}
        self.notes: list[Note] = []
        self.files: list[str] = []
        self.version = 4
        self.anonymous_trees = 0

    def document(self, path: Path) -> Document:
        parsed = parse_file(path)
        root = self.root_element(parsed)
        self.version, source = self.format_version(parsed, root)
        main_tree = root.get("main_tree_to_execute")
        self.read_file(parsed, root, chain=())
        if main_tree is None and len(self.trees) == 1:
            main_tree = next(iter(self.trees))
        for palette in self.sources.models:
            self.read_palette(Path(palette))
        if self.sources.search_path:
            self.search_subtrees()
        return Document(
            path=str(path), format_version=self.version, format_source=source,
            trees=MappingProxyType(dict(self.trees)), models=MappingProxyType(dict(self.models)),
            main_tree=main_tree, notes=tuple(self.notes), files=tuple(self.files))

    @staticmethod
    def root_element(parsed: ParsedXml) -> etree._Element:
        root = parsed.root
        if root.tag != "root":
            raise InputError(f"the first element is <{root.tag}>; BehaviorTree.CPP expects <root>",
                             parsed.location(root), rule="xml-root")
        return root

    def format_version(self, parsed: ParsedXml, root: etree._Element) -> tuple[int, str]:
        where = parsed.location(root)
        declared = root.get("BTCPP_format")
        if self.force_version is not None:
            if declared is not None and declared.strip()[:1] != str(self.force_version):
                self.notes.append(Note(where, "note", f"format forced to {self.force_version}"
                                       f" although the file says BTCPP_format=\"{declared}\"",
                                       "format-forced"))
            return self.force_version, "forced"
        if declared is not None and declared.strip()[:1] in ("3", "4"):
            return int(declared.strip()[0]), "attribute"
        version, reason = _infer_version(root)
        said = f"BTCPP_format=\"{declared}\" is not 3 or 4" if declared is not None \
            else "no BTCPP_format attribute"
        self.notes.append(Note(where, "note", f"{said}: read as format {version} ({reason})",
                               "format-inferred"))
        return version, f"inferred: {reason}"

    def read_file(self, parsed: ParsedXml, root: etree._Element, chain: tuple[str, ...]) -> None:
        self.files.append(parsed.path)
        self.notes.extend(parsed.notes)
        chain = chain + (os.path.realpath(parsed.path),)
        model_sections = 0
        for child in root:
            if not isinstance(child.tag, str):
                continue
            if child.tag == "include":
                self.include(parsed, child, chain)
            elif child.tag == "BehaviorTree":
                self.add_tree(parsed, child)
            elif child.tag == "TreeNodesModel":
                model_sections += 1
                if model_sections > 1:
                    raise InputError("only one <TreeNodesModel> is allowed per file",
                                     parsed.location(child), rule="xml-structure")
                self.read_models(parsed, child)

    def include(self, parsed: ParsedXml, element: etree._Element, chain: tuple[str, ...]) -> None:
        where = parsed.location(element)
        target = element.get("path")
        if target is None:
            raise InputError("<include> without a path attribute", where, rule="include")
        if element.get("ros_pkg") is not None and not os.path.isabs(target):
            self.notes.append(Note(where, "warning",
                                   f"<include ros_pkg=\"{element.get('ros_pkg')}\" path=\"{target}\">"
                                   " names a ROS package, which btverify cannot resolve; "
                                   "the include is skipped", "include-ros-pkg"))
            return
        resolved = Path(parsed.path).parent / target
        real = os.path.realpath(resolved)
        if real in chain:
            cycle = " -> ".join(chain[chain.index(real):] + (real,))
            raise InputError(f"include cycle: {cycle}", where, rule="include-cycle",
                             hint="remove one of the <include>s of this cycle")
        if not os.path.lexists(resolved):
            raise InputError(f"included file not found: {resolved}", where, rule="include-missing",
                             hint="include paths are relative to the including file")
        if any(os.path.realpath(f) == real for f in self.files):
            return
        included = parse_file(resolved, referenced_at=where)
        root = self.root_element(included)
        declared = root.get("BTCPP_format")
        if declared is not None and declared.strip()[:1] != str(self.version):
            self.notes.append(Note(included.location(root), "warning",
                                   f"included file says BTCPP_format=\"{declared}\"; it is read as "
                                   f"format {self.version}, like the file that includes it",
                                   "format-mismatch"))
        self.read_file(included, root, chain)

    def read_palette(self, path: Path) -> None:
        """The `<TreeNodesModel>` of a palette file, for IDs not declared yet (the
        tree's own files come first); its trees are not loaded."""
        if any(os.path.realpath(f) == os.path.realpath(path) for f in self.files):
            return
        parsed = parse_file(path)
        root = self.root_element(parsed)
        self.files.append(parsed.path)
        self.notes.extend(parsed.notes)
        declared = dict(self.models)
        sections = [c for c in root if isinstance(c.tag, str) and c.tag == "TreeNodesModel"]
        if not sections:
            raise InputError("the palette has no <TreeNodesModel>", parsed.location(root),
                             rule="palette",
                             hint="--models (and [tool.btverify] models) name files of "
                                  "node models, such as Nav2's nav2_tree_nodes.xml")
        for section in sections:
            self.read_models(parsed, section)
        self.models.update(declared)

    def search_subtrees(self) -> None:
        """Load, as includes, the search path's files that define the SubTrees still
        missing, until none is missing or no file defines the missing ones."""
        candidates = iter(self.search_files())
        while True:
            missing = self.missing_subtrees()
            if not missing:
                return
            found = None
            for path in candidates:
                parsed = self.parse_candidate(path)
                if parsed is not None and missing & _tree_ids(parsed.root):
                    found = parsed
                    break
            if found is None:
                return
            self.read_file(found, found.root, chain=())

    def search_files(self) -> list[Path]:
        files = []
        for folder in self.sources.search_path:
            listed = sorted(p for p in Path(folder).iterdir()
                            if p.suffix == ".xml" and p.is_file())
            files.extend(listed)
            if len(files) > MAX_SEARCH_FILES:
                raise InputError(f"the search path holds more than {MAX_SEARCH_FILES} "
                                 f".xml files", None, rule="search-path",
                                 hint=f"name fewer folders; {folder} is one of them")
        loaded = {os.path.realpath(f) for f in self.files}
        return [p for p in files if os.path.realpath(p) not in loaded]

    def parse_candidate(self, path: Path) -> ParsedXml | None:
        try:
            parsed = parse_file(path)
            self.root_element(parsed)
        except InputError as error:
            self.notes.append(Note(Location(str(path), 1), "warning",
                                   f"search path: {path} is skipped: {error.message}",
                                   "search-path"))
            return None
        return parsed

    def missing_subtrees(self) -> set[str]:
        """Tree IDs that a SubTree of a loaded tree names and no loaded file defines."""
        named = {node.id for tree in self.trees.values() if tree.root is not None
                 for node in tree.root.walk() if node.kind is NodeKind.SUBTREE}
        return named - set(self.trees)

    def add_tree(self, parsed: ParsedXml, element: etree._Element) -> None:
        where = parsed.location(element)
        tree_id = element.get("ID")
        if tree_id is None:
            tree_id = f"BehaviorTree_{self.anonymous_trees}"
            self.anonymous_trees += 1
        children = [c for c in element if isinstance(c.tag, str)]
        if len(children) > 1:
            raise InputError(f"<BehaviorTree ID=\"{tree_id}\"> must have exactly 1 child, "
                             f"it has {len(children)}", where, rule="xml-structure",
                             hint="wrap the children in a <Sequence> (or another control node)")
        if tree_id in self.trees:
            first = self.trees[tree_id].location
            self.notes.append(Note(where, "warning", f"tree \"{tree_id}\" is defined again "
                                   f"(first at {first}); the later definition is used, as in "
                                   "BehaviorTree.CPP", "tree-redefined"))
        root = self.build_nodes(parsed, children[0]) if children else None
        self.trees[tree_id] = TreeDef(tree_id, root, where)

    def build_nodes(self, parsed: ParsedXml, top: etree._Element) -> Node:
        """The Node tree under `top`, built without recursion: elements are listed in
        pre-order, then built from the last to the first, so children exist first."""
        order: list[etree._Element] = []
        parents: list[int] = []
        stack = [(top, -1)]
        while stack:
            element, parent = stack.pop()
            index = len(order)
            order.append(element)
            parents.append(parent)
            stack.extend((c, index) for c in reversed(element) if isinstance(c.tag, str))
        children: list[list[Node]] = [[] for _ in order]
        node = None
        for index in range(len(order) - 1, -1, -1):
            node = self.make_node(parsed, order[index], tuple(reversed(children[index])))
            if parents[index] >= 0:
                children[parents[index]].append(node)
        return node

    def make_node(self, parsed: ParsedXml, element: etree._Element,
                  children: tuple[Node, ...]) -> Node:
        where = parsed.location(element)
        tag = element.tag
        kind = EXPLICIT_TAGS.get(tag) or (V3_SUBTREE_TAGS.get(tag) if self.version == 3 else None)
        if kind is not None and not element.get("ID"):
            raise InputError(f"<{tag}> must have the attribute ID", where, rule="xml-structure",
                             hint=f"write <{tag} ID=\"TheNodeType\" .../>")
        ports, conditions, metadata = [], [], []
        for key, value in element.attrib.items():
            if key == "name" or (key == "ID" and kind is not None):
                continue
            if key in CONDITION_ATTRIBUTES:
                conditions.append((key, value))
            elif _is_port(key) or (self.version == 3 and key in V3_SUBTREE_ATTRIBUTES):
                ports.append((key, value))
            else:
                metadata.append((key, value))  # editor data; also `ID` on a compact node
        return Node(tag=tag, id=element.get("ID") if kind is not None else tag,
                    name=element.get("name"), location=where, kind=kind, ports=tuple(ports),
                    conditions=tuple(conditions), metadata=tuple(metadata), children=children)

    def read_models(self, parsed: ParsedXml, section: etree._Element) -> None:
        for element in section:
            if not isinstance(element.tag, str):
                continue
            where = parsed.location(element)
            kind = EXPLICIT_TAGS.get(element.tag)
            if kind is None:
                self.notes.append(Note(where, "warning", f"<{element.tag}> in <TreeNodesModel> is "
                                       "not a node model (Action, Condition, Control, Decorator, "
                                       "SubTree); ignored", "model-ignored"))
                continue
            model_id = element.get("ID")
            if not model_id:
                raise InputError(f"<{element.tag}> in <TreeNodesModel> must have the attribute ID",
                                 where, rule="xml-structure")
            ports = []
            for port in element:
                direction = PORT_ELEMENTS.get(port.tag) if isinstance(port.tag, str) else None
                if direction is None:
                    continue
                name = port.get("name")
                if not name:
                    raise InputError(f"<{port.tag}> of model \"{model_id}\" has no name",
                                     parsed.location(port), rule="xml-structure")
                text = (port.text or "").strip() or None
                ports.append(PortDeclaration(name=name, direction=direction,
                                             type=port.get("type"), default=port.get("default"),
                                             description=port.get("description") or text))
            self.models[model_id] = NodeModel(model_id, kind, tuple(ports), where)


def _tree_ids(root: etree._Element) -> set[str]:
    return {child.get("ID") for child in root
            if isinstance(child.tag, str) and child.tag == "BehaviorTree"}


def _is_port(attribute: str) -> bool:
    """BT.CPP `IsAllowedPortName`: starts with a letter and is not `ID`/`name`; the SubTree
    switch `_autoremap` also counts (it is a port of the SubTree node here)."""
    return attribute == "_autoremap" or (attribute[:1].isascii() and attribute[:1].isalpha()
                                         and attribute not in ("ID", "name"))


def _infer_version(root: etree._Element) -> tuple[int, str]:
    """The format a file without a usable BTCPP_format is written in, and why."""
    v3_evidence: list[str] = []
    v4_evidence: list[str] = []
    v3_builtins, v4_builtins = catalogue.builtins(3), catalogue.builtins(4)
    for element in root.iter():
        if not isinstance(element.tag, str):
            continue
        node_id = element.get("ID") if element.tag in EXPLICIT_TAGS else element.tag
        if node_id is None:
            continue
        in_v3, in_v4 = node_id in v3_builtins, node_id in v4_builtins
        if (in_v3 and not in_v4) or (not in_v4 and catalogue.replacement(node_id)):
            v3_evidence.append(node_id)
        elif in_v4 and not in_v3:
            v4_evidence.append(node_id)
        for key in element.attrib:
            if key in V3_SUBTREE_ATTRIBUTES:
                v3_evidence.append(key)
            elif key in CONDITION_ATTRIBUTES or key == "_autoremap":
                v4_evidence.append(key)
            elif in_v3 and in_v4 and key[:1].isalpha():
                v3_ports = {p.name for p in v3_builtins[node_id].ports}
                v4_ports = {p.name for p in v4_builtins[node_id].ports}
                if key in v3_ports - v4_ports or catalogue.renamed_port(node_id, key):
                    v3_evidence.append(f"{node_id} {key}")
                elif key in v4_ports - v3_ports:
                    v4_evidence.append(f"{node_id} {key}")
    if v3_evidence and not v4_evidence:
        return 3, "v3-only " + ", ".join(sorted(set(v3_evidence))[:3])
    if v4_evidence and not v3_evidence:
        return 4, "v4-only " + ", ".join(sorted(set(v4_evidence))[:3])
    if v3_evidence and v4_evidence:
        return 4, ("both v3-only " + ", ".join(sorted(set(v3_evidence))[:2]) + " and v4-only "
                   + ", ".join(sorted(set(v4_evidence))[:2]) + "; BT.CPP 4.8 reads it as 4")
    if root.get("main_tree_to_execute") is not None:
        return 3, "main_tree_to_execute without BTCPP_format, as v3 files are written"
    return 4, "nothing version-specific; BT.CPP 4.8 reads it as 4"
