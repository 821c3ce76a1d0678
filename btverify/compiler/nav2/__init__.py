"""Compiler models of Nav2's control nodes and decorators, one node kind per file, each
following the same Nav2 source (and commit) as its executor class in
`btverify.executor.nav2`."""
