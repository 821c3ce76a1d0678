"""`btverify certify DIR`: re-check every proof certificate in DIR (written by `check
--certificate DIR`) with fresh Z3 solvers, trusting nothing the engine concluded
(`btverify.engines.smt.certificate`), and compare the system it is about with the one
btverify compiles from the tree and spec it names (so a certificate about an edited
transition relation, or a stale one, is rejected). Prints one line per certificate; exit 0 when every
one is accepted, 1 when one is rejected, 2 when DIR holds no certificate.
"""

from __future__ import annotations

import argparse
import json
import os

HELP = "re-check the proof certificates written by check --certificate"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("directory", metavar="DIR", help="a directory of certificates")


def run(args: argparse.Namespace) -> int:
    from btverify.engines.smt.certificate import Rejected, check, load, same_system
    from btverify.errors import InputError
    from btverify.userfile import read_bytes

    def read_text(path: str) -> str:
        return read_bytes(path, "certificate").decode("utf-8", errors="replace")

    directory = args.directory
    if not os.path.isdir(directory):
        raise InputError(f"{directory} is not a directory",
                         hint="give the directory passed to check --certificate")
    manifests = sorted(n for n in os.listdir(directory) if n.endswith(".json"))
    if not manifests:
        raise InputError(f"no certificate in {directory}",
                         hint="write some with btverify check --certificate DIR")
    rejected = 0
    for name in manifests:
        path = os.path.join(directory, name)
        try:
            manifest = json.loads(read_text(path))
            if not isinstance(manifest, dict):
                raise Rejected("the manifest is not a JSON object")
            definitions = str(manifest.get("definitions", ""))
            if os.path.basename(definitions) != definitions or not definitions:
                raise Rejected("the manifest names its definitions outside DIR")
            certificate = load(manifest, read_text(os.path.join(directory, definitions)))
            check(certificate)
            current = _regenerated(manifest, certificate.system)
            if current is not None:
                same_system(certificate, current)
        except (Rejected, ValueError, InputError) as error:
            rejected += 1
            print(f"REJECTED  {name}: {error}")
            continue
        print(f"ACCEPTED  {manifest.get('property', name)} ({certificate.kind}, "
              f"k = {certificate.k})")
    return 1 if rejected else 0


def _regenerated(manifest: dict, system: str):
    """The symbolic system of the manifest's tree, spec and property as btverify
    compiles them now, or None when the manifest names none."""
    from btverify.check import _plan
    from btverify.compiler import compile_tree
    from btverify.engines.smt import ENCODING
    from btverify.engines.smt.certificate import Rejected
    from btverify.engines.smt.l2s import liveness_to_safety
    from btverify.engines.smt.symbolic import symbolic
    from btverify.expand import expand
    from btverify.loader import load as load_tree
    from btverify.custom_nodes import with_custom_semantics
    from btverify.properties.translate import query_for
    from btverify.spec.load import load as load_spec

    tree_path, spec_path, name = (manifest.get(k) for k in ("tree", "spec", "property"))
    if not all(isinstance(x, str) for x in (tree_path, spec_path, name)):
        return None
    env = load_spec(spec_path)
    if name not in env.properties:
        raise Rejected(f"{spec_path} has no property {name} any more")
    tree = with_custom_semantics(expand(load_tree(tree_path), env.main_tree), env)
    compilation = compile_tree(tree, env)
    plan = _plan(compilation, env, env.properties[name])
    compilation = compilation.observing(compilation.needed_by(plan.atoms.values()))
    translation = query_for(compilation.system, plan.formula,
                            [f for _, f in plan.assumptions], plan.atoms.__getitem__)
    sym = symbolic(translation.query, ENCODING)
    if system == "liveness-to-safety":
        sym = liveness_to_safety(sym)
    return sym
