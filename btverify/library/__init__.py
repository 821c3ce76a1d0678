"""Node libraries shipped with btverify: spec files a spec imports by name
(`import = ["btverify:nav2"]`). A spec that imports one may define again any sensor,
world variable or leaf model the library defines: its own definition replaces the
library's (`btverify.spec.load`)."""

from __future__ import annotations

from importlib import resources

PREFIX = "btverify:"


def names() -> list[str]:
    """The libraries there are."""
    return sorted(p.name.removesuffix(".toml") for p in resources.files(__package__).iterdir()
                  if p.name.endswith(".toml"))


def path_of(name: str) -> str | None:
    """The file of library `name`, or None if there is no such library."""
    if name not in names():
        return None
    return str(resources.files(__package__).joinpath(f"{name}.toml"))


def is_library_file(path: str) -> bool:
    return any(path == path_of(name) for name in names())
