"""The intermediate representation: expressions (`expr`), transition systems (`system`),
the queries engines answer about them (`query`), cone-of-influence reduction (`coi`) and
compilation to Python (`codegen`)."""
