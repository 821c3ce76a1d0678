"""The property language (docs/properties.md): LTL over ticks with past and bounded
operators, on top of the script language's expressions.

Modules, in pipeline order:

* `ast`: the immutable formula tree;
* `parser`: `parse_formula(text, location)`, errors at the spec's line:col;
* `atoms`: atoms (`running(n)`, `sensor.x`, comparisons ...) as IR expressions over a
  compiled tree;
* `past`: past operators as monitor variables;
* `safety`: which properties are safety properties, their bad states as past formulas;
* `buchi`: the GPVW tableau, LTL to generalized Büchi automata;
* `translate`: `query_for(system, formula, assumptions, atom)`, the engine query.
"""

from btverify.properties.parser import parse_formula

__all__ = ["parse_formula"]
