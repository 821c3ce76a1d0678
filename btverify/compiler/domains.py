"""Finite sorts for the spec's domains (DESIGN.md, "Strings are abstracted").

A Bool domain is `BOOL`, a bounded Int domain an `IntSort`, a string domain an
`EnumSort` of its listed values plus `OTHER` when it is open (one value standing for
every string not listed; equality stays exact).
"""

from __future__ import annotations

from btverify.ir.expr import BOOL, EnumSort, IntSort, Sort
from btverify.spec.model import BoolDomain, Domain, IntDomain

OTHER = "<other>"


def domain_sort(name: str, domain: Domain) -> Sort:
    if isinstance(domain, BoolDomain):
        return BOOL
    if isinstance(domain, IntDomain):
        return IntSort(domain.low, domain.high)
    values = tuple(domain.values) + ((OTHER,) if domain.open else ())
    return EnumSort(name, values)


def value_of(sort: Sort, value):
    """A spec value (bool, int, str) as a value of `sort`."""
    if isinstance(sort, EnumSort):
        text = str(value)
        return text if text in sort.values_ else OTHER
    return value
