"""Reading a file a user named: bounded in size, every failure an `InputError`.

`read_bytes(path, what, limit)` is how every input of btverify (trees, specs, scenarios,
traces) reaches memory. Only a regular file is read, so that a directory, a FIFO with no
writer or a device such as `/dev/zero` is refused at once instead of failing obscurely,
blocking, or filling the memory; and at most `limit` bytes are ever read, whatever the
file claims its size is. A name the operating system cannot take (a NUL character in it)
is an input error like a missing file. `read_json(path, what, limit)` is the one reader
of JSON inputs (scenarios, traces): `read_bytes`, then `parse_json`, whose errors are
`InputError`s at the file and line of the fault.
"""

from __future__ import annotations

import errno
import json
import os
import re
import stat
import sys

from btverify.document import Location
from btverify.errors import InputError

MAX_INPUT_BYTES = 16 * 1024 * 1024
"""The default limit: far above any tree, spec, scenario or trace written by hand."""


def read_bytes(path: str | os.PathLike[str], what: str, limit: int = MAX_INPUT_BYTES,
               referenced_at: Location | None = None, hint: str | None = None,
               oversize_rule: str | None = None) -> bytes:
    """The content of the regular file `path` (a `what`: "spec file", "trace" ...).

    Errors are placed at `referenced_at` (where the name was written, for an import or
    an include) when given, else at the file itself; `hint` says what to do when the
    file cannot be opened. `oversize_rule` is the lint rule of a file over `limit`."""
    name = os.fspath(path)
    where = referenced_at or Location(name, 1)
    try:
        mode = os.stat(name).st_mode
        if stat.S_ISDIR(mode):
            raise InputError(f"cannot read {what} {name}: it is a directory", where,
                             hint=hint or f"name a {what}, not the directory holding it")
        if not stat.S_ISREG(mode):
            raise InputError(f"cannot read {what} {name}: it is {_kind_of(mode)}, not a "
                             "regular file", where, hint=hint or f"name a {what} on disk")
        with open(name, "rb") as handle:
            data = handle.read(limit + 1)
    except OSError as error:
        loop = " (a symbolic link loop)" if error.errno == errno.ELOOP else ""
        raise InputError(f"cannot read {what} {name}: {error.strerror}{loop}", where,
                         hint=hint) from None
    except ValueError:  # the name holds a NUL character, which no file name can
        raise InputError(f"cannot read {what} {name!r}: a file name cannot contain a NUL "
                         "character", where, hint=hint) from None
    if len(data) > limit:
        raise InputError(f"{what} {name} is larger than the {limit} bytes accepted",
                         Location(name, 1), hint="is this the right file?", rule=oversize_rule)
    return data


def check_output_file(path: str, option: str) -> None:
    """Refuse at once, before any work, a file to write that is not a regular file (a
    FIFO would block the run, a device swallow the report), or whose directory is
    missing or not writable."""
    name = os.fspath(path)
    try:
        mode = os.stat(name).st_mode
    except FileNotFoundError:
        mode = None
    except (OSError, ValueError) as error:
        raise InputError(f"cannot write {option} {name!r}: "
                         f"{getattr(error, 'strerror', None) or error}",
                         hint=f"give {option} a file in a writable directory") from None
    if mode is not None and not stat.S_ISREG(mode):
        raise InputError(f"cannot write {option} {name}: it is {_kind_of(mode)}, not a "
                         "regular file", hint=f"give {option} a file name")
    check_output_dir(os.path.dirname(os.path.abspath(name)), option, create=False,
                     what=f"the directory of {name}")


def check_output_dir(path: str, option: str, create: bool = True,
                     what: str = "the output directory") -> None:
    """Refuse at once a directory to write into that is something else, or that this
    process cannot write. A missing directory is accepted when it can be created
    (`create`), that is when its nearest existing parent is a writable directory."""
    name = os.fspath(path)
    probe = os.path.abspath(name)
    try:
        while not os.path.lexists(probe) and create:
            probe = os.path.dirname(probe)
        mode = os.stat(probe).st_mode
    except (OSError, ValueError) as error:
        raise InputError(f"cannot use {name!r} as {what} ({option}): "
                         f"{getattr(error, 'strerror', None) or error}",
                         hint=f"give {option} an existing, writable directory") from None
    if not stat.S_ISDIR(mode):
        raise InputError(f"cannot use {name} as {what} ({option}): {probe} is "
                         f"{_kind_of(mode)}, not a directory",
                         hint=f"give {option} a directory")
    if not os.access(probe, os.W_OK | os.X_OK):
        raise InputError(f"cannot use {name} as {what} ({option}): {probe} is not "
                         "writable",
                         hint=f"give {option} a directory you can write to")


def _kind_of(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    if stat.S_ISREG(mode):
        return "a regular file"
    return "not a regular file"


class _DuplicateKey(Exception):
    def __init__(self, key: str):
        super().__init__(key)
        self.key = key


def _refuse_duplicates(pairs: list[tuple[str, object]]) -> dict:
    result: dict = {}
    for key, value in pairs:
        if key in result:
            raise _DuplicateKey(key)
        result[key] = value
    return result


def read_json(path: str, what: str, limit: int = MAX_INPUT_BYTES, hint: str | None = None
              ) -> tuple[object, str]:
    """The JSON document in the file `path` (a `what`) and its text: read as
    `read_bytes` reads (`limit`, `hint` when it cannot be opened), parsed by
    `parse_json`."""
    data = read_bytes(path, what, limit, hint=hint)
    return parse_json(data, path, what), data.decode("utf-8")


def parse_json(data: bytes, path: str, what: str, hint: str | None = None) -> object:
    """The JSON document `data` (the content of the `what` at `path`). Invalid UTF-8 or
    JSON, nesting too deep for the parser, a number of more digits than Python
    converts, and a key written twice in one object (which JSON readers resolve
    differently: the last wins in Python) are `InputError`s at their line, with `hint`
    when given."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        line = data[:error.start].count(b"\n") + 1
        raise InputError(f"the {what} is not valid UTF-8", Location(path, line, 1),
                         hint=hint) from None
    try:
        return json.loads(text, object_pairs_hook=_refuse_duplicates)
    except json.JSONDecodeError as error:
        raise InputError(f"the {what} is not JSON: {error.msg}",
                         Location(path, error.lineno, error.colno), hint=hint) from None
    except RecursionError:
        raise InputError(f"the {what} nests arrays or objects too deeply",
                         Location(path, 1, 1), hint=hint) from None
    except _DuplicateKey as duplicate:
        raise InputError(f"the key {json.dumps(duplicate.key)} appears twice in one object",
                         _second_occurrence(text, duplicate.key, path),
                         hint=hint or "keep one of them") from None
    except ValueError:  # a number of more digits than Python converts
        raise InputError(f"a number of more than {sys.get_int_max_str_digits()} digits "
                         "(Python's integer conversion limit)",
                         _long_number(text, path),
                         hint="BehaviorTree.CPP numbers have at most 20 digits") from None


def _long_number(text: str, path: str) -> Location:
    """Where the first run of more digits than Python converts starts."""
    found = re.search(r"[0-9]{%d,}" % (sys.get_int_max_str_digits() + 1), text)
    offset = found.start() if found else 0
    line = text.count("\n", 0, offset) + 1
    return Location(path, line, offset - (text.rfind("\n", 0, offset) + 1) + 1)


def _second_occurrence(text: str, key: str, path: str) -> Location:
    """Where `key` is written as a key for the second time (its first one else)."""
    pattern = re.compile(re.escape(json.dumps(key)) + r"\s*:")
    matches = [m.start() for m, _ in zip(pattern.finditer(text), range(2))]
    offset = matches[-1] if matches else 0
    line = text.count("\n", 0, offset) + 1
    return Location(path, line, offset - (text.rfind("\n", 0, offset) + 1) + 1)
