"""The BehaviorTree.CPP v4 script language: one parse, several evaluations.

Scripts (`Script`, `ScriptCondition`, `_skipIf` ... `_post`), leaf-model effects and
property atoms share this language. `parse_script` / `parse_expression` give an
immutable AST (`btverify.script.ast`); `evaluate` runs it concretely against a
`ScriptEnvironment`, as BT.CPP 4.8.2 would; the compiler evaluates the same AST
symbolically. The SPEC dialect (`Dialect.SPEC`) adds dotted names and calls for spec
files and properties, and `TokenStream` + `ExpressionParser` let the property language
parse its own operators around these expressions.

Modules: `lexer` (tokens), `parser` (precedence climbing), `ast` (nodes), `values`
(BT::Any conversions), `types` (blackboard entry typing), `evaluator` (concrete
semantics), `walk` (visitor, names read/written), `unparse` (AST -> text).
"""

from btverify.script.ast import (
    Assign, Binary, Call, Comparison, Expr, Literal, Name, Node, Program, Ternary, Unary,
)
from btverify.script.errors import ScriptRuntimeError, ScriptSyntaxError
from btverify.script.evaluator import (
    MappingEnvironment, ScriptEnvironment, evaluate, evaluate_condition,
)
from btverify.script.lexer import Dialect, Token, TokenKind, tokenize
from btverify.script.parser import (
    ExpressionParser, Precedence, TokenStream, parse_expression, parse_script,
)
from btverify.script.types import (
    Entry, assign, convert_from_string, copy_into, write_from_outside,
)
from btverify.script.unparse import unparse
from btverify.script.values import EMPTY, to_bool, to_double, to_string
from btverify.script.walk import names_read, names_written, walk

__all__ = [
    "Assign", "Binary", "Call", "Comparison", "Dialect", "EMPTY", "Entry", "Expr",
    "ExpressionParser", "Literal", "MappingEnvironment", "Name", "Node", "Precedence",
    "Program", "ScriptEnvironment", "ScriptRuntimeError", "ScriptSyntaxError", "Ternary",
    "Token", "TokenKind", "TokenStream", "Unary", "assign", "convert_from_string",
    "copy_into", "evaluate", "evaluate_condition", "names_read", "names_written",
    "parse_expression", "parse_script", "to_bool", "to_double", "to_string", "tokenize",
    "unparse", "walk", "write_from_outside",
]
