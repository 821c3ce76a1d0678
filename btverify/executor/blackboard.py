"""BT.CPP's blackboard: typed entries, SubTree scopes, remapping (src/blackboard.cpp).

An `Entry` has a declared type (None while it is not strongly typed), a value (`EMPTY`
when it exists without one: declared by a port) and a `sequence_id` that every write
increments (WasEntryUpdated and SkipUnlessUpdated compare it).

A `Blackboard` is one scope: the root tree's, or one per SubTree instance, whose parent
is the scope the SubTree node sits in. A key is looked up locally first, then through
the SubTree's remapping (`port="{key}"`), then, with `_autoremap`, in the parent (keys
starting with `_` excepted). `@key` always names the root scope's `key`. `unset` only
removes a local entry, as BT.CPP does. An entry's `type` is None for
`BT::AnyTypeAllowed` (no string converter) and `BT::Any` after a `set<BT::Any>` (whose
converter throws); neither is strongly typed.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

from btverify.executor.errors import logic_error, runtime_error
from btverify.executor.types import (
    ANY_TYPE, STRING_TYPE, ConversionError, casting_is_safe, from_string, is_strongly_typed, value_type,
)
from btverify.script.values import EMPTY


@dataclass
class Entry:
    """A stored entry, named as the script's snapshot of one (`btverify.script.types.Entry`):
    `declared`: the type it was declared with (None: not strongly typed); `cpp_type`: the
    C++ type of the value held (`long` for a script integer, `int` for one written with
    set<int>); `sequence_id` counts its writes."""

    declared: str | None
    value: object = EMPTY
    cpp_type: str | None = None
    sequence_id: int = 0

    def write(self, value: object, cpp_type: str | None) -> None:
        self.value = value
        self.cpp_type = cpp_type
        self.sequence_id += 1


class Blackboard:
    """One blackboard scope. `links`: local key -> parent key; `autoremap` as above."""

    def __init__(self, parent: "Blackboard | None" = None,
                 links: Mapping[str, str] | None = None, autoremap: bool = False):
        self.parent = parent
        self.links = dict(links or {})
        self.autoremap = autoremap
        self.storage: dict[str, Entry] = {}

    @property
    def root(self) -> "Blackboard":
        scope = self
        while scope.parent is not None:
            scope = scope.parent
        return scope

    def _forward(self, key: str) -> str | None:
        """The parent key that local `key` stands for, or None if it is local."""
        if self.parent is None:
            return None
        if key in self.links:
            return self.links[key]
        if self.autoremap and not key.startswith("_"):
            return key
        return None

    def get_entry(self, key: str) -> Entry | None:
        """BT.CPP `Blackboard::getEntry`: local, remapped, autoremapped; `@` is root."""
        if key.startswith("@"):
            return self.root.get_entry(key[1:])
        if key in self.storage:
            return self.storage[key]
        forward = self._forward(key)
        return self.parent.get_entry(forward) if forward is not None else None

    def create_entry(self, key: str, cpp_type: str | None) -> Entry:
        """BT.CPP `Blackboard::createEntry`: the existing entry, or a new empty one where
        remapping says; a strongly typed entry cannot be re-declared with another type."""
        if key.startswith("@"):
            return self.root.create_entry(key[1:], cpp_type)
        existing = self.storage.get(key)
        if existing is not None:
            if (existing.declared != cpp_type and is_strongly_typed(existing.declared)
                    and is_strongly_typed(cpp_type)):
                raise logic_error(
                    f"Blackboard entry [{key}]: once declared, the type of a port shall not "
                    f"change. Previously declared type [{existing.declared}], current type "
                    f"[{cpp_type}]")
            return existing
        forward = self._forward(key)
        if forward is not None:
            return self.parent.create_entry(forward, cpp_type)
        entry = Entry(cpp_type if is_strongly_typed(cpp_type) or cpp_type == ANY_TYPE else None)
        self.storage[key] = entry
        return entry

    def set(self, key: str, value: object, cpp_type: str | None = None) -> None:
        """BT.CPP `Blackboard::set<T>(key, value)`, T being `cpp_type` (default: the type
        the binding gives `value`). A new entry written with a string stays untyped."""
        cpp_type = cpp_type if cpp_type is not None else value_type(value)
        if key.startswith("@"):
            self.root.set(key[1:], value, cpp_type)
            return
        entry = self.storage.get(key)
        if entry is None:
            declared = None if cpp_type == STRING_TYPE else cpp_type
            self.create_entry(key, declared).write(value, cpp_type)
            return
        if not is_strongly_typed(entry.declared):
            entry.declared = cpp_type
            entry.write(value, cpp_type)
            return
        if entry.declared != cpp_type and entry.declared != value_type(value):
            if isinstance(value, str):
                cpp_type = entry.declared
            value = self._converted(key, entry, value, cpp_type)
        entry.write(value, cpp_type)

    def set_any(self, key: str, value: object, held_type: str | None) -> None:
        """BT.CPP `Blackboard::set<BT::Any>` (what SetBlackboard does): no conversion.
        A new entry takes the held value's type; an entry that is not strongly typed
        becomes a `BT::Any` entry; a strongly typed entry must already have the held
        type, else it is BT.CPP's LogicError."""
        if key.startswith("@"):
            self.root.set_any(key[1:], value, held_type)
            return
        entry = self.storage.get(key)
        if entry is None:
            self.create_entry(key, held_type).write(value, held_type)
            return
        if not is_strongly_typed(entry.declared):
            entry.declared = ANY_TYPE
            entry.write(value, held_type)
            return
        if entry.declared != held_type:
            raise logic_error(
                f"Blackboard::set({key}): once declared, the type of a port shall not "
                f"change. Previously declared type [{entry.declared}], current type [{ANY_TYPE}]")
        entry.write(value, held_type)

    @staticmethod
    def _converted(key: str, entry: Entry, value: object, cpp_type: str | None) -> object:
        if isinstance(value, str):
            try:
                return from_string(value, entry.declared)
            except ConversionError as error:
                raise runtime_error(str(error)) from None
        if casting_is_safe(entry.declared, value):
            return value
        raise logic_error(
            f"Blackboard::set({key}): once declared, the type of a port shall not change. "
            f"Previously declared type [{entry.declared}], current type [{cpp_type}]")

    def unset(self, key: str) -> None:
        """BT.CPP `Blackboard::unset`: removes a *local* entry only."""
        self.storage.pop(key, None)

    def snapshot(self) -> dict[str, object]:
        """Local entries, sorted by key: value, or None for an entry without a value."""
        return {key: (None if entry.value is EMPTY else entry.value)
                for key, entry in sorted(self.storage.items())}
