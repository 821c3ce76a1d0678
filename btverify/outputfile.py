"""Writing the files btverify produces (reports, traces, logs) without harming others.

`check_replaceable(path, ours)` refuses, as an InputError, a path that is a symbolic link
(never followed), something other than a regular file (a FIFO, a device, a directory: no
hang on open), or a regular file that `ours(path)` does not recognise as a previous
output of btverify. `write_output(path, content, ours)` then writes the content to a
temporary file in the same directory and renames it into place, so that a reader (or a
concurrent run writing the same name) sees the old file or the new one, never half of
one; the temporary file is removed when writing fails or is interrupted.
"""

from __future__ import annotations

import os
import stat
import tempfile
from typing import Callable

from btverify.document import Location
from btverify.errors import InputError

_UMASK = os.umask(0)
os.umask(_UMASK)


def check_replaceable(path: str, ours: Callable[[str], bool], what: str,
                      hint: str) -> None:
    """Refuse `path` unless it is absent or a regular file `ours` recognises."""
    try:
        mode = os.lstat(path).st_mode
    except FileNotFoundError:
        return
    except OSError as error:
        raise InputError(f"cannot write the {what} {path}: {error.strerror}",
                         Location(path, 1, 1), hint=hint) from None
    if stat.S_ISLNK(mode):
        problem = "is a symbolic link; btverify does not write through links"
    elif stat.S_ISDIR(mode):
        problem = "is a directory"
    elif not stat.S_ISREG(mode):
        problem = "is not a regular file (a FIFO, socket or device)"
    elif not ours(path):
        problem = f"exists and is not a btverify {what}; not overwriting it"
    else:
        return
    raise InputError(f"{path} {problem}", Location(path, 1, 1), hint=hint)


def write_output(path: str, content: str | bytes, ours: Callable[[str], bool], what: str,
                 hint: str) -> None:
    """Write `content` to `path` atomically, replacing only a previous output."""
    check_replaceable(path, ours, what, hint)
    data = content.encode("utf-8") if isinstance(content, str) else content
    directory = os.path.dirname(path) or "."
    temporary = None
    try:
        handle, temporary = tempfile.mkstemp(
            dir=directory, prefix=f".{os.path.basename(path)}.", suffix=".tmp")
        with os.fdopen(handle, "wb") as stream:
            stream.write(data)
        os.chmod(temporary, 0o644 & ~_UMASK)
        os.replace(temporary, path)
        temporary = None
    except OSError as error:
        raise InputError(f"cannot write the {what} {path}: {error.strerror}",
                         Location(path, 1, 1), hint=hint) from None
    finally:
        if temporary is not None:
            _remove(temporary)


def _remove(path: str) -> None:
    try:
        os.unlink(path)
    except OSError:
        pass
