"""The names of the mutation operators (`btverify.mutate.operators` says what each
does), kept apart so that `btverify mutate --help` lists them without importing lxml,
the loader or the checker."""

OPERATORS = ("swap-control", "parallel-threshold", "retry-count", "duration", "drop-child",
             "drop-decorator", "reorder-children", "negate-condition", "guard",
             "subtree-remap", "script")
