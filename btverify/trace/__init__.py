"""Counterexample traces, one module per job: the model (`model`), JSON reading and
validation (`jsonio`), where they are written (`files`), the text timeline
(`timeline`), building them from an engine's result (`build`), what their variable
names stand for (`variables`), and replay on the reference executor (`replay`).
Import from the module: the package itself imports nothing, so that reading the model
does not load the executor."""
