"""Inverter (BT.CPP src/decorators/inverter_node.cpp): SUCCESS <-> FAILURE; RUNNING and
SKIPPED pass through."""

from btverify.compiler.decorators.mapping import MappingDecorator

INVERTER = MappingDecorator({"SUCCESS": "FAILURE", "FAILURE": "SUCCESS"},
                            "src/decorators/inverter_node.cpp")
