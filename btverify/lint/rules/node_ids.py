"""Node IDs that nothing declares, and BT.CPP v3 names in a v4 file.

An ID that is not builtin, not in a `<TreeNodesModel>` and has no leaf model is a custom
node btverify knows nothing about (it will be treated as havoc). That is a warning, since
custom nodes are registered in C++ where lint cannot see them, unless the ID looks like a
misspelt builtin (then it is an error) or a builtin of the other format version (the
file's version may have been inferred wrongly). A v3-only builtin in a v4 file is an error naming its v4 replacement
(BT.CPP 4.8 refuses it: `Node not recognized: SequenceStar`).
"""

from __future__ import annotations

import difflib
from dataclasses import replace
from typing import Iterator

from btverify import catalogue
from btverify.document import NodeKind
from btverify.lint.context import LintContext, registration_id
from btverify.lint.finding import Finding, Rule

UNKNOWN_NODE = Rule("unknown-node", "node ID that is not builtin and not declared anywhere",
                    "warning")
V3_NODE = Rule("v3-node", "BT.CPP v3 node ID in a v4 file", "error")
RULES = (UNKNOWN_NODE, V3_NODE)


def check(context: LintContext) -> Iterator[Finding]:
    """Errors at every use; a plain unknown custom node once, at its first use."""
    builtin_ids = sorted(catalogue.builtins(context.version))
    uses: dict[str, list] = {}
    for _, node in context.nodes():
        if context.declaration(node) is None:
            uses.setdefault(registration_id(node), []).append(node.location)
    for node_id, locations in uses.items():
        successor = catalogue.replacement(node_id)
        if context.version == 4 and successor is not None:
            for location in locations:
                yield Finding(location, "error",
                              f"'{node_id}' is a BT.CPP v3 node; BT.CPP 4 does not know it",
                              V3_NODE.id, hint=f"use '{successor}'")
            continue
        finding = _unknown(context, node_id, locations[0], builtin_ids)
        if finding.severity == "error":
            yield finding
            yield from (replace(finding, location=where) for where in locations[1:])
        else:
            more = len(locations) - 1
            suffix = f" (used {more} more time{'s' if more > 1 else ''})" if more else ""
            yield replace(finding, message=finding.message + suffix)


def _misspelt_builtin(node_id: str, builtin_ids: list[str]) -> str | None:
    """The builtin `node_id` is a slip of the keyboard away from: the same letters in
    another case, or nearly the same letters and length (`Sequnce`, `Fallbak`)."""
    for candidate in builtin_ids:
        if candidate.lower() == node_id.lower():
            return candidate
    for candidate in difflib.get_close_matches(node_id, builtin_ids, n=3, cutoff=0.85):
        if abs(len(candidate) - len(node_id)) <= 1:
            return candidate
    return None


def _unknown(context, node_id, location, builtin_ids) -> Finding:
    version = context.version
    close = _misspelt_builtin(node_id, builtin_ids)
    if close:
        return Finding(location, "error",
                       f"unknown node ID '{node_id}' (not a BT.CPP {version} builtin)",
                       UNKNOWN_NODE.id, hint=f"did you mean '{close}'?")
    other = 3 if version == 4 else 4
    if catalogue.builtin(node_id, other) is not None:
        return Finding(location, "error",
                       f"'{node_id}' is a BT.CPP {other} builtin, but this file is read as "
                       f"format {version} ({context.document.format_source})",
                       UNKNOWN_NODE.id,
                       hint=f"set BTCPP_format=\"{other}\" on <root> or pass --version {other}")
    declared = sum(model.kind is not NodeKind.SUBTREE
                   for model in context.document.models.values())
    if declared:
        return Finding(location, "warning",
                       f"unknown node ID '{node_id}': not builtin, and not among the "
                       f"{declared} node types of the file's TreeNodesModel", UNKNOWN_NODE.id,
                       hint="add it to <TreeNodesModel> (Groot needs it there too)")
    return Finding(location, "warning",
                   f"unknown node ID '{node_id}': not builtin and not declared in a "
                   "TreeNodesModel or leaf model; it will be treated as an unmodelled "
                   "custom node", UNKNOWN_NODE.id,
                   hint="declare its ports in <TreeNodesModel> or give it a leaf model")
