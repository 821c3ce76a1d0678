"""The report formats: each module of a format defines a `Renderer` (its name, how it
renders a `RunReport`, and how it recognises a file it wrote, so that `--output`
replaces only a previous report). `FORMATS` is the registry the command line's
`--format` choices come from; it names the modules without importing them, so that
building the command line stays cheap."""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Callable

from btverify.report.model import RunReport


@dataclass(frozen=True)
class RenderOptions:
    """`base_dir`: the directory file URIs are written relative to (SARIF, JUnit)."""

    base_dir: str = "."


@dataclass(frozen=True)
class Renderer:
    name: str
    summary: str
    render: Callable[[RunReport, RenderOptions], str]
    recognises: Callable[[str], bool]


@dataclass(frozen=True)
class Format:
    """A registered format: its `--format` name, a line of help, its module."""

    name: str
    summary: str
    module: str

    def renderer(self) -> Renderer:
        renderer = importlib.import_module(self.module).RENDERER
        assert renderer.name == self.name, (renderer.name, self.name)
        return renderer


FORMATS: dict[str, Format] = {f.name: f for f in (
    Format("text", "for people (default)", "btverify.report.text"),
    Format("json", "btverify-report version 2 (schemas/btverify-report-2.schema.json)",
           "btverify.report.json"),
    Format("sarif", "SARIF 2.1.0, for GitHub code scanning", "btverify.report.sarif"),
    Format("junit", "JUnit XML, for GitLab and Jenkins (UNKNOWN is skipped)",
           "btverify.report.junit"),
)}


def renderer(name: str) -> Renderer:
    return FORMATS[name].renderer()
