"""`--models FILE` and `--search-path DIR`, the options of every command that loads a
tree: palettes and SubTree folders beyond the tree's own files (`btverify.project`),
added before those of `[tool.btverify]`."""

from __future__ import annotations

import argparse

from btverify.project import TreeSources, sources_for


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--models", action="append", default=[], metavar="FILE",
                        help="a <TreeNodesModel> palette (e.g. Nav2's nav2_tree_nodes.xml) "
                             "declaring the tree's nodes (repeatable; also [tool.btverify] "
                             "models)")
    parser.add_argument("--search-path", action="append", default=[], metavar="DIR",
                        dest="search_path",
                        help="a folder of files defining SubTrees the tree uses "
                             "(repeatable; also [tool.btverify] search_path)")


def flags(args: argparse.Namespace) -> tuple[tuple[str, ...], tuple[str, ...]]:
    """The palettes and folders named on the command line."""
    return tuple(args.models), tuple(args.search_path)


def of(args: argparse.Namespace, tree_path: str) -> TreeSources:
    """The sources of the tree at `tree_path`: the command line's, then its project's."""
    models, search_path = flags(args)
    return sources_for(tree_path, models, search_path)
