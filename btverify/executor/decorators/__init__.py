"""Builtin decorator nodes of BT.CPP 4.8.2, one node kind per module."""
