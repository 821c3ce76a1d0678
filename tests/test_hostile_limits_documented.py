"""docs/limits.md is the one place every bound is documented: its table must list each
`MAX_` constant of btverify with the value the code uses."""

import importlib
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
ROW = re.compile(r"^\| `(btverify(?:\.\w+)+)\.(\w+)` \| ([^|]+) \|", re.MULTILINE)


def documented() -> dict[tuple[str, str], str]:
    text = (ROOT / "docs" / "limits.md").read_text(encoding="utf-8")
    return {(module, name): value.strip() for module, name, value in ROW.findall(text)}


def test_every_documented_bound_has_the_value_of_its_constant():
    rows = documented()
    assert len(rows) > 20
    for (module, name), value in rows.items():
        assert str(getattr(importlib.import_module(module), name)) == value, (module, name)


def test_every_max_constant_of_the_code_is_documented():
    rows = documented()
    for source in (ROOT / "btverify").rglob("*.py"):
        module = ".".join(source.relative_to(ROOT).with_suffix("").parts)
        for name in re.findall(r"^(MAX_\w+) =", source.read_text(encoding="utf-8"),
                               re.MULTILINE):
            assert (module, name) in rows, f"{module}.{name} is not in docs/limits.md"
