"""The engines btverify can run, by name: the one table the command line's `--engine`
choices and `check.Options` derive from.

An engine is a module with `check(query, limits, progress, session) -> EngineResult`
(`btverify.engines`); it is imported when first run, so listing the engines costs nothing.
Adding an engine is its module and one line of `ENGINES`.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

DEFAULT = "auto"


@dataclass(frozen=True)
class Engine:
    """`name` as the user types it, `summary` for `--help`, `module` the module whose
    `check` answers a query."""

    name: str
    summary: str
    module: str

    def run(self, query, limits, progress=None, session=None):
        from btverify.engines import Limits, Session
        check = importlib.import_module(self.module).check
        return check(query, limits or Limits(), progress, session or Session())


ENGINES: tuple[Engine, ...] = (
    Engine("auto", "explicit and smt side by side, the first conclusive answer wins",
           "btverify.engines.portfolio"),
    Engine("explicit", "exhaustive exploration of the reachable states",
           "btverify.engines.explicit"),
    Engine("smt", "Z3: bounded model checking, k-induction and PDR proofs",
           "btverify.engines.smt"),
)


def names() -> tuple[str, ...]:
    return tuple(e.name for e in ENGINES)


def engine_named(name: str) -> Engine:
    """The engine called `name`; ValueError for an unknown name."""
    for engine in ENGINES:
        if engine.name == name:
            return engine
    raise ValueError(f"unknown engine {name!r} (engines: {', '.join(names())})")
