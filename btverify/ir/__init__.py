"""The intermediate representation: expressions (`expr`), transition systems (`system`),
cone-of-influence reduction (`coi`) and compilation to Python (`codegen`)."""
