"""The soundness campaign: the suite's differential checks, run at random for a time budget.

`python -m tests.campaign --minutes M` (see `__main__`). The suite runs the same checks on
a fixed, derandomized sample (`tests/conftest.py`); the campaign draws fresh ones.
"""
