"""The HTML timeline of a counterexample: one self-contained file (no network, no
external script or style; a Content-Security-Policy forbids any load), to attach to a
pull request or a CI job.

It shows the violated property and its formula, the tree (every instance, nested) with
each node's status at the chosen tick, a slider and step buttons to move through the
ticks (the loop of a lasso marked), the inputs of the tick, the events, the blackboard
entries and world variables after it, and the XML lines of the nodes involved. The
trace travels as JSON inside the page; the page's script reads it and writes every
value with `textContent`, so nothing from the trace is ever parsed as HTML.
"""

from __future__ import annotations

import html
import json
import os

from btverify.outputfile import write_output
from btverify.trace.model import Trace
from btverify.compiler.variables import Entry, World

MARKER = '<meta name="generator" content="btverify timeline">'

_STYLE = """
body { font: 14px/1.4 system-ui, sans-serif; margin: 1em; color: #222; }
header h1 { font-size: 1.3em; margin: 0 0 .2em; }
code, pre { font-family: ui-monospace, monospace; }
#controls { margin: .8em 0; display: flex; gap: .6em; align-items: center; }
#main { display: flex; gap: 2em; align-items: flex-start; }
#tree { min-width: 22em; }
#tree ul { list-style: none; padding-left: 1.2em; margin: 0; }
#tree > ul { padding-left: 0; }
.node { white-space: nowrap; }
.status { display: inline-block; min-width: 5.5em; text-align: center; border-radius: 3px;
          padding: 0 .3em; margin-right: .4em; font-size: .85em; background: #eee; }
.status.RUNNING { background: #ffd866; } .status.SUCCESS { background: #8fd18f; }
.status.FAILURE { background: #f08a8a; } .status.IDLE { background: #e4e4e4; }
.involved > .label { font-weight: bold; }
table { border-collapse: collapse; margin-bottom: 1em; }
td, th { border: 1px solid #ccc; padding: .1em .5em; text-align: left; }
#loop { color: #a05; }
"""

_SCRIPT = """
(function () {
  const data = JSON.parse(document.getElementById("trace-data").textContent);
  const slider = document.getElementById("tick");
  const label = document.getElementById("tick-label");
  const loop = document.getElementById("loop");
  const show = v => v === null || v === undefined ? "-" : (v === true ? "true" :
    (v === false ? "false" : String(v)));
  function fill(id, rows) {
    const body = document.getElementById(id);
    body.replaceChildren();
    for (const [name, value] of rows) {
      const tr = document.createElement("tr");
      const a = document.createElement("td"); a.textContent = name;
      const b = document.createElement("td"); b.textContent = show(value);
      tr.append(a, b); body.append(tr);
    }
  }
  function render(index) {
    const step = data.steps[index];
    label.textContent = "tick " + step.tick + " of " + data.steps.length;
    loop.textContent = data.loop_start !== null && index >= data.loop_start ?
      "in the loop (ticks " + data.steps[data.loop_start].tick + ".." +
      data.steps[data.steps.length - 1].tick + " repeat forever)" : "";
    for (const badge of document.querySelectorAll(".status[data-uid]")) {
      const status = step.state["status." + badge.dataset.uid];
      badge.textContent = status === undefined ? "not modelled" : status;
      badge.className = "status " + (status || "");
    }
    fill("inputs", data.inputs.map(v => [v.label, step.inputs[v.name]]));
    fill("events", data.events.filter(v => step.state[v.name]).map(v => [v.label, true]));
    fill("entries", data.entries.map(v => [v.label, step.state[v.name]]));
    fill("world", data.world.map(v => [v.label, step.state[v.name]]));
    document.getElementById("prev").disabled = index === 0;
    document.getElementById("next").disabled = index === data.steps.length - 1;
  }
  slider.addEventListener("input", () => render(Number(slider.value)));
  document.getElementById("prev").addEventListener("click", () => {
    slider.value = Number(slider.value) - 1; render(Number(slider.value)); });
  document.getElementById("next").addEventListener("click", () => {
    slider.value = Number(slider.value) + 1; render(Number(slider.value)); });
  render(0);
})();
"""


def _entry_label(entry: Entry) -> str:
    """As the compiler labels an entry (`btverify.compiler.entries`)."""
    return f"blackboard entry {entry.key}" + (f" (scope {entry.scope})" if entry.scope
                                               else "")


def _data(trace: Trace) -> dict:
    groups: dict[str, list[dict]] = {"input": [], "event": [], "blackboard": [], "world": []}
    for var in trace.variables:
        if var.group in groups:
            groups[var.group].append({"name": var.name, "label": var.label})
    names = {name for step in trace.steps for name in step.state}
    shown = {v["name"] for g in groups.values() for v in g}
    for name in sorted(names - shown):
        meaning = trace.meanings.get(name)
        if isinstance(meaning, Entry):
            groups["blackboard"].append({"name": name, "label": _entry_label(meaning)})
        elif isinstance(meaning, World):
            groups["world"].append({"name": name,
                                    "label": f"world variable {meaning.world}"})
    return {"steps": [{"tick": s.tick, "inputs": dict(s.inputs), "state": dict(s.state)}
                      for s in trace.steps],
            "loop_start": trace.loop_start, "inputs": groups["input"],
            "events": groups["event"], "entries": groups["blackboard"],
            "world": groups["world"]}


def _tree(trace: Trace) -> str:
    children: dict[int, list] = {}
    for instance in trace.instances:
        children.setdefault(instance.parent, []).append(instance)
    involved = {node.path for node in trace.nodes}

    def items(parent: int) -> str:
        parts = []
        for instance in children.get(parent, []):
            title = instance.name if instance.name and instance.name != instance.id else ""
            label = html.escape(instance.id + (f' "{title}"' if title else ""))
            css = "node involved" if instance.path in involved else "node"
            parts.append(
                f'<li class="{css}" data-path="{html.escape(instance.path, quote=True)}">'
                f'<span class="status" data-uid="{instance.uid}"></span>'
                f'<span class="label">{label}</span>'
                f' <small>{html.escape(os.path.basename(instance.location.file))}:'
                f'{instance.location.line}</small>'
                + (f"<ul>{items(instance.uid)}</ul>" if instance.uid in children else "")
                + "</li>")
        return "".join(parts)

    return f"<ul>{items(0)}</ul>"


def render_html(trace: Trace) -> str:
    """The timeline page of `trace`."""
    data = json.dumps(_data(trace)).replace("<", "\\u003c")
    nodes = "".join(f"<li><code>{html.escape(str(n.location))}</code> "
                    f"<code>{html.escape(n.xml or n.id)}</code></li>" for n in trace.nodes)
    shape = "a lasso" if trace.is_lasso else f"{len(trace.steps)} ticks"
    return f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8">
{MARKER}
<meta http-equiv="Content-Security-Policy" content="default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'">
<title>{html.escape(trace.property)}: counterexample</title>
<style>{_STYLE}</style></head>
<body>
<header><h1 id="property">{html.escape(trace.property)} is violated</h1>
<div>formula: <code id="formula">{html.escape(trace.formula)}</code></div>
<div>tree <code>{html.escape(trace.main_tree)}</code>, counterexample of {shape}</div></header>
<div id="controls"><button id="prev" type="button">&larr; previous</button>
<input id="tick" type="range" min="0" max="{len(trace.steps) - 1}" value="0">
<button id="next" type="button">next &rarr;</button>
<span id="tick-label"></span> <span id="loop"></span></div>
<div id="main">
<section id="tree"><h2>Tree</h2>{_tree(trace)}</section>
<section id="values">
<h2>Inputs of the tick</h2><table><tbody id="inputs"></tbody></table>
<h2>Events</h2><table><tbody id="events"></tbody></table>
<h2>Blackboard entries</h2><table><tbody id="entries"></tbody></table>
<h2>World variables</h2><table><tbody id="world"></tbody></table>
</section></div>
<section id="xml"><h2>XML of the nodes involved</h2><ul>{nodes}</ul></section>
<script type="application/json" id="trace-data">{data}</script>
<script>{_SCRIPT}</script>
</body></html>
"""


def is_timeline(path: str) -> bool:
    try:
        with open(path, encoding="utf-8") as handle:
            return MARKER in handle.read(4096)
    except (OSError, UnicodeDecodeError):
        return False


def write_html(trace: Trace, path: str) -> None:
    """Write the timeline page of `trace` to `path` (only over a previous one)."""
    write_output(path, render_html(trace), is_timeline, "HTML timeline",
                 hint="choose another file name, or move this file away")
