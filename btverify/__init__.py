"""btverify: formal verification and model checking for BehaviorTree.CPP trees."""

__version__ = "0.1.0"
