/* foonlogic explore: the page over the JSON API (docs/explore.md).
 *
 * Every text that comes from the knowledge base is put in the page with
 * textContent (never innerHTML), and graph labels are drawn on a canvas,
 * so a label such as `<script>` or `"quoted"` shows as text.
 */
"use strict";

const $ = (sel) => document.querySelector(sel);
const state = { level: 3, focus: null, goal: null, upload: null, tree: null, cy: null, treeCy: null };
window.explorer = state;          // for the browser tests and the curious

// -- small helpers -------------------------------------------------------------------

function el(tag, attrs, ...children) {
  const node = document.createElement(tag);
  for (const [k, v] of Object.entries(attrs || {})) {
    if (k === "class") node.className = v;
    else if (k === "text") node.textContent = v;
    else if (k.startsWith("on")) node.addEventListener(k.slice(2), v);
    else node.setAttribute(k, v);
  }
  for (const c of children) node.append(c instanceof Node ? c : document.createTextNode(String(c)));
  return node;
}

async function api(path, body) {
  const opts = body === undefined ? {} : {
    method: "POST", headers: { "Content-Type": "application/json" }, body: JSON.stringify(body) };
  const res = await fetch(path, opts);
  const type = res.headers.get("Content-Type") || "";
  const data = type.includes("json") ? await res.json() : await res.blob();
  if (!res.ok) throw new Error(data && data.error ? data.error : `${res.status} ${res.statusText}`);
  return data;
}

const pct = (p) => `${(100 * p).toPrecision(4).replace(/\.?0+$/, "").replace(/\.?0+e/, "e")}%`;

function stateText(s) { return typeof s === "string" ? s : `${s.label} [${s.relative}]`; }

function objectText(o) {
  let t = o.label;
  if (o.states && o.states.length) t += ` [${o.states.map(stateText).join(", ")}]`;
  if (o.ingredients && o.ingredients.length) t += ` {${o.ingredients.join(", ")}}`;
  return t;
}

/* An object as FOON writes it: the label, then one chip per S line. */
function objectView(o) {
  const box = el("span", {}, el("span", { class: "label", text: o.label }));
  const lines = (o.foon || []).slice(1);
  for (const line of lines) {
    const parts = line.split("\t").slice(1);
    box.append(" ", el("span", { class: "state", title: line, text: parts.join(" ") }));
  }
  if (!o.foon) for (const text of foonStates(o)) box.append(" ", el("span", { class: "state", text }));
  return box;
}

/* The S lines of an object as FOON writes them (ingredients on `contains`, else the first state). */
function foonStates(o) {
  const states = o.states || [], ings = o.ingredients || [];
  const out = states.map(stateText);
  if (ings.length) {
    const i = states.findIndex((s) => s === "contains");
    const braces = `{${ings.join(",")}}`;
    if (i >= 0) out[i] += ` ${braces}`;
    else if (out.length) out[0] += ` ${braces}`;
    else out.push(`contains ${braces}`);
  }
  return out;
}

function download(name, blob) {
  const a = el("a", { href: URL.createObjectURL(blob), download: name });
  document.body.append(a); a.click(); a.remove();
  setTimeout(() => URL.revokeObjectURL(a.href), 1000);
}

function safeLink(url) {
  try {
    const u = new URL(url);
    if (u.protocol === "http:" || u.protocol === "https:")
      return el("a", { href: u.href, target: "_blank", rel: "noopener noreferrer", text: url });
  } catch (e) { /* not a URL: shown as text */ }
  return el("span", { text: url });
}

// -- graphs --------------------------------------------------------------------------------

const COLOURS = { robot: "#4c72b0", human: "#dd8452", object: "#9be15d", motion: "#d62728",
                  goal: "#d62728", focus: "#ff7f0e" };

const STYLE = [
  { selector: "node", style: { "label": "data(label)", "font-size": 10, "text-wrap": "wrap",
      "text-max-width": 140, "text-valign": "center", "text-halign": "center",
      "font-family": "DejaVu Sans, sans-serif" } },
  { selector: "node.object", style: { "shape": "ellipse", "background-color": COLOURS.object,
      "width": 150, "height": 46, "border-width": 1, "border-color": "#5f8f34" } },
  { selector: "node.motion", style: { "shape": "round-rectangle", "background-color": COLOURS.motion,
      "color": "#fff", "height": 30, "text-max-width": 220,
      "width": (n) => Math.min(230, Math.max(90, 6.2 * String(n.data("label")).length + 16)) } },
  { selector: "node.robot", style: { "background-color": COLOURS.robot } },
  { selector: "node.human", style: { "background-color": COLOURS.human } },
  { selector: "node.undone", style: { "background-color": "#999", "border-width": 3, "border-color": COLOURS.motion } },
  { selector: "node.focus", style: { "border-width": 4, "border-color": COLOURS.focus } },
  { selector: "node.goal", style: { "border-width": 4, "border-color": COLOURS.goal } },
  { selector: "node:selected", style: { "overlay-opacity": 0.15 } },
  { selector: "edge", style: { "width": 1.5, "line-color": "#8c96a0", "target-arrow-color": "#8c96a0",
      "target-arrow-shape": "triangle", "curve-style": "bezier" } },
];

function makeGraph(container, graph, decorate) {
  const elements = [];
  for (const n of graph.nodes) {
    const classes = [n.kind];
    if (decorate) classes.push(...decorate(n));
    elements.push({ group: "nodes", data: { id: n.id, label: n.kind === "object" ? n.text : n.text, raw: n },
                    classes: classes.join(" ") });
  }
  graph.edges.forEach((e, i) => elements.push({ group: "edges", data: { id: `e${i}`, source: e.source, target: e.target } }));
  const cy = cytoscape({ container, elements, style: STYLE, wheelSensitivity: 0.3,
                         layout: { name: "preset" } });
  layered(cy);
  return cy;
}

/* A layered layout, as graphviz's dot draws FOON graphs: a node one layer below the
 * lowest of its predecessors (cycles broken where they close), each layer ordered by
 * the mean place of its predecessors, then centred. */
function layered(cy) {
  const nodes = cy.nodes().toArray(), id = (n) => n.id();
  const preds = new Map(nodes.map((n) => [id(n), []])), succs = new Map(nodes.map((n) => [id(n), []]));
  cy.edges().forEach((e) => {
    const s = e.source().id(), t = e.target().id();
    if (s !== t) { succs.get(s).push(t); preds.get(t).push(s); }
  });
  const indeg = new Map(nodes.map((n) => [id(n), preds.get(id(n)).length]));
  const depth = new Map(), done = new Set(), queue = nodes.filter((n) => indeg.get(id(n)) === 0).map(id);
  nodes.forEach((n) => depth.set(id(n), 0));
  while (done.size < nodes.length) {
    if (!queue.length) {                      // a cycle: take the node with the fewest open inputs
      const rest = nodes.map(id).filter((k) => !done.has(k));
      rest.sort((a, b) => indeg.get(a) - indeg.get(b));
      queue.push(rest[0]);
    }
    const k = queue.shift();
    if (done.has(k)) continue;
    done.add(k);
    for (const t of succs.get(k)) {
      if (done.has(t)) continue;
      depth.set(t, Math.max(depth.get(t), depth.get(k) + 1));
      indeg.set(t, indeg.get(t) - 1);
      if (indeg.get(t) === 0) queue.push(t);
    }
  }
  for (const n of nodes) {                    // kitchen objects just above their first use
    const k = id(n), ss = succs.get(k);
    if (!preds.get(k).length && ss.length) depth.set(k, Math.max(0, Math.min(...ss.map((t) => depth.get(t))) - 1));
  }
  const layers = [];
  nodes.forEach((n) => { const d = depth.get(id(n)); (layers[d] = layers[d] || []).push(n); });
  const place = new Map();
  layers.forEach((layer, d) => {
    if (!layer) { layers[d] = []; return; }
    if (d > 0) {
      const key = (n) => { const ps = preds.get(id(n)).filter((p) => place.has(p));
                           return ps.length ? ps.reduce((a, p) => a + place.get(p), 0) / ps.length : 1e9; };
      const keys = new Map(layer.map((n) => [id(n), key(n)]));
      layer.sort((a, b) => keys.get(id(a)) - keys.get(id(b)));
    }
    layer.forEach((n, i) => place.set(id(n), i - (layer.length - 1) / 2));
  });
  const gap = 24, rowHeight = 72;
  cy.batch(() => layers.forEach((layer, d) => {
    const width = layer.reduce((a, n) => a + n.outerWidth() + gap, -gap);
    let x = -width / 2;
    for (const n of layer) {
      n.position({ x: x + n.outerWidth() / 2, y: d * rowHeight });
      x += n.outerWidth() + gap;
    }
  }));
  cy.fit(undefined, 20);
  if (cy.zoom() > 1.2) { cy.zoom(1.2); cy.center(); }
}

/* A tall graph gets a tall box (the page scrolls), so that its labels stay readable. */
function fitHeight(cy, box) {
  const bb = cy.elements().boundingBox();
  const want = Math.min(1800, Math.max(360, Math.ceil(bb.h * 0.9 + 40)));
  if (want > box.clientHeight) {
    box.style.height = `${want}px`;
    cy.resize();
    cy.fit(undefined, 20);
    if (cy.zoom() > 1.2) { cy.zoom(1.2); cy.center(); }
  }
}

/* The shown graph as a standalone SVG document (positions as on screen). */
function graphSvg(cy) {
  const bb = cy.elements().boundingBox({ includeLabels: true });
  const pad = 20, w = Math.ceil(bb.w + 2 * pad), h = Math.ceil(bb.h + 2 * pad);
  const X = (x) => (x - bb.x1 + pad).toFixed(1), Y = (y) => (y - bb.y1 + pad).toFixed(1);
  const esc = (s) => String(s).replace(/&/g, "&amp;").replace(/</g, "&lt;").replace(/>/g, "&gt;")
                              .replace(/"/g, "&quot;").replace(/'/g, "&#39;");
  const out = [`<?xml version="1.0" encoding="UTF-8"?>`,
    `<svg xmlns="http://www.w3.org/2000/svg" width="${w}" height="${h}" viewBox="0 0 ${w} ${h}" font-family="DejaVu Sans, sans-serif" font-size="10">`,
    `<defs><marker id="arrow" viewBox="0 0 10 10" refX="10" refY="5" markerWidth="7" markerHeight="7" orient="auto-start-reverse"><path d="M0,0L10,5L0,10z" fill="#8c96a0"/></marker></defs>`,
    `<rect width="100%" height="100%" fill="#fff"/>`];
  cy.edges().forEach((e) => {
    const s = e.sourceEndpoint(), t = e.targetEndpoint();
    out.push(`<line x1="${X(s.x)}" y1="${Y(s.y)}" x2="${X(t.x)}" y2="${Y(t.y)}" stroke="#8c96a0" stroke-width="1.5" marker-end="url(#arrow)"/>`);
  });
  cy.nodes().forEach((n) => {
    const p = n.position(), nw = n.width(), nh = n.height();
    const fill = n.style("background-color"), bw = parseFloat(n.style("border-width")) || 0;
    const stroke = bw ? ` stroke="${n.style("border-color")}" stroke-width="${bw}"` : "";
    if (n.hasClass("object"))
      out.push(`<ellipse cx="${X(p.x)}" cy="${Y(p.y)}" rx="${nw / 2}" ry="${nh / 2}" fill="${fill}"${stroke}/>`);
    else
      out.push(`<rect x="${X(p.x - nw / 2)}" y="${Y(p.y - nh / 2)}" width="${nw}" height="${nh}" rx="6" fill="${fill}"${stroke}/>`);
    const lines = wrapText(String(n.data("label")), 26);
    const colour = n.hasClass("motion") ? "#fff" : "#1d2329";
    lines.forEach((line, i) => {
      const dy = (i - (lines.length - 1) / 2) * 12 + 3.5;
      out.push(`<text x="${X(p.x)}" y="${Y(p.y + dy)}" text-anchor="middle" fill="${colour}">${esc(line)}</text>`);
    });
  });
  out.push("</svg>");
  return out.join("\n");
}

function wrapText(text, width) {
  const lines = []; let line = "";
  for (const word of text.split(" ")) {
    if (line && line.length + 1 + word.length > width) { lines.push(line); line = word; }
    else line = line ? `${line} ${word}` : word;
  }
  lines.push(line);
  return lines;
}

function exportSvg(cy, name) { download(name, new Blob([graphSvg(cy)], { type: "image/svg+xml" })); }
function exportPng(cy, name) { download(name, cy.png({ output: "blob", bg: "#ffffff", full: true, scale: 2 })); }

// -- browse -----------------------------------------------------------------------------------

const HOOD_LIMIT = 40;           // units per side drawn; the totals are always said
let searchSeq = 0;
async function search(text, list, info, pick) {
  const seq = ++searchSeq;
  const data = await api(`/api/objects?q=${encodeURIComponent(text)}&level=${state.level}&limit=60`);
  if (seq !== searchSeq && list === $("#results")) return;
  list.replaceChildren();
  if (info) info.textContent = data.total > data.objects.length
    ? `${data.total} objects match; the first ${data.objects.length}:` : `${data.total} object(s) at level ${data.level}`;
  for (const o of data.objects) {
    const li = el("li", { onclick: () => pick(o, li) }, objectView(o),
                  el("span", { class: "deg", text: `made by ${o.made_by} · used by ${o.used_by}` }));
    li.dataset.text = o.text;
    list.append(li);
  }
}

async function showNeighbourhood(obj) {
  state.focus = obj;
  const data = await api(`/api/neighbourhood?object=${encodeURIComponent(JSON.stringify(
    { label: obj.label, states: obj.states, ingredients: obj.ingredients }))}&level=${state.level}&limit=${HOOD_LIMIT}`);
  const focus = data.object;
  $("#graph-title").replaceChildren(el("span", { text: `Level ${data.level}: ` }), objectView(focus));
  if (state.cy) state.cy.destroy();
  state.cy = makeGraph($("#graph"), data.graph, (n) => (n.focus ? ["focus"] : []));
  const objects = data.graph.nodes.filter((n) => n.kind === "object").length;
  $("#graph-info").textContent = `${data.graph.nodes.length} nodes: ${objects} objects, ` +
    `${data.graph.nodes.length - objects} motions; made by ${data.made_by_total} unit(s), used by ${data.used_by_total}` +
    (data.made_by_total > data.made_by.length || data.used_by_total > data.used_by.length
      ? ` (the first ${HOOD_LIMIT} of each shown)` : "") + ". " +
    "Click a motion for the unit, an object to move there.";
  state.units = Object.fromEntries([...data.made_by, ...data.used_by].map((u) => [u.id, u]));
  state.cy.on("tap", "node", (ev) => {
    const raw = ev.target.data("raw");
    if (raw.kind === "motion") showUnit(state.units[raw.unit]);
    else if (!raw.focus) { state.picked = raw; showNeighbourhood(raw).catch(showError); }
  });
  const units = [...data.made_by, ...data.used_by];
  $("#unit").replaceChildren(...units.slice(0, 1).map(unitBox));
  for (const b of ["#browse-svg", "#browse-png", "#browse-goal"]) $(b).disabled = false;
}

function unitBox(u) {
  const box = el("div", { class: "unit-box", id: `unit-${u.id}` });
  const head = el("h4", {}, el("span", { class: "motion", text: u.motion }), ` unit ${u.id}`);
  if (u.performer) head.append(" ", el("span", { class: `performer-${u.performer}`, text: `${u.performer} ${u.success_rate !== null ? pct(u.success_rate) : ""}` }));
  if (u.time) head.append(el("span", { class: "muted", text: ` (${u.time.start}–${u.time.end})` }));
  box.append(head);
  const table = el("table");
  const row = (name, objs) => table.append(el("tr", {}, el("th", { text: name }),
    el("td", {}, ...objs.map((o) => el("div", {}, objectView(o), o.active === 1 ? el("span", { class: "muted", text: " (in motion)" }) : "")))));
  row("inputs", u.inputs); row("outputs", u.outputs);
  box.append(table);
  const prov = el("div", { class: "muted" }, "from: ");
  (u.sources || []).forEach((f, i) => {
    const line = u.source_lines && u.source_lines[i] ? `:${u.source_lines[i]}` : "";
    prov.append(el("span", { class: "source", text: `${f}${line}` }));
    const urls = (u.source_urls || {})[f] || [];
    for (const url of urls) prov.append(" — ", safeLink(url));
    if (i < u.sources.length - 1) prov.append("; ");
  });
  box.append(prov);
  return box;
}

function showUnit(u) { if (u) $("#unit").replaceChildren(unitBox(u)); }

// -- task trees ----------------------------------------------------------------------------

function chooseGoal(o) {
  state.goal = { label: o.label, states: o.states, ingredients: o.ingredients };
  $("#goal").classList.remove("muted");
  $("#goal").replaceChildren(el("span", { text: "goal: " }), objectView(o));
}

async function retrieveTree(ev) {
  ev.preventDefault();
  $("#tree-error").textContent = "";
  if (!state.goal) { $("#tree-error").textContent = "choose a goal first (search it above)"; return; }
  const hs = $("#human-steps").value.trim();
  const body = { goal: state.goal, method: $("#method").value, level: Number($("#tree-level").value),
                 robot: $("#robot").value || null, human_steps: hs === "auto" ? "auto" : Number(hs) };
  if (hs !== "auto" && !/^\d+$/.test(hs)) { $("#tree-error").textContent = "human steps: a number, or auto"; return; }
  if ($("#kitchen").value === "__upload__") {
    if (!state.upload) { $("#tree-error").textContent = "choose a kitchen file to upload"; return; }
    body.kitchen = state.upload;
  } else body.kitchen_name = $("#kitchen").value;
  state.request = body;
  $("#retrieve").disabled = true;
  try { showTree(await api("/api/retrieve", body)); }
  catch (e) { $("#tree-error").textContent = e.message; clearTree(); }
  finally { $("#retrieve").disabled = false; }
}

function clearTree() {
  state.tree = null;
  $("#tree-graph").style.height = "";
  if (state.treeCy) { state.treeCy.destroy(); state.treeCy = null; }
  $("#steps").replaceChildren(); $("#table tbody").replaceChildren();
  $("#missing").classList.remove("shown");
  for (const b of ["#tree-svg", "#tree-png", "#tree-dot", "#tree-json"]) $(b).disabled = true;
}

function showTree(t) {
  clearTree();
  state.tree = t;
  $("#tree-json").disabled = false;
  const goal = objectText(t.goal);
  if (!t.found) {
    $("#tree-summary").textContent = `No task tree for ${goal}.`;
    const box = $("#missing");
    box.replaceChildren(el("div", { text: t.explanation }));
    const alts = t.missing_alternatives.length ? t.missing_alternatives : (t.missing.length ? [t.missing] : []);
    if (alts.length) {
      const list = el("ul", { id: "missing-items" });
      alts.forEach((alt, i) => list.append(el("li", {}, i ? "or: " : "add: ",
        ...alt.flatMap((o, j) => [j ? " and " : "", objectView(o)]))));
      box.append(list);
    }
    box.classList.add("shown");
    return;
  }
  const human = t.human_steps ? `, ${t.human_steps} by the human` : "";
  $("#tree-summary").replaceChildren(
    el("span", { text: `Task tree for ${goal}: ` }),
    el("b", { id: "step-count", text: `${t.steps.length} step(s)` }),
    el("span", { text: `, success probability ` }),
    el("b", { id: "probability", text: pct(t.success_probability) }),
    el("span", { text: ` (${t.method}, level ${t.level}${human})` }));
  state.treeCy = makeGraph($("#tree-graph"), t.graph, (n) =>
    n.kind === "motion" ? [n.performer] : (n.goal ? ["goal"] : []));
  fitHeight(state.treeCy, $("#tree-graph"));
  t.steps.forEach((s) => {
    $("#steps").append(el("li", {},
      el("span", { class: `performer-${s.performer}`, text: `${s.performer} ${pct(s.success_rate)}` }), " ",
      el("span", { class: "motion", text: s.motion }), " ",
      ...s.inputs.flatMap((o, j) => [j ? ", " : "", objectView(o)]), " → ",
      ...s.outputs.flatMap((o, j) => [j ? ", " : "", objectView(o)]),
      el("span", { class: "muted", text: ` (unit ${s.unit})` })));
  });
  for (const row of t.table) {
    const tr = el("tr", { class: row.human_steps === t.human_steps ? "chosen-row" : "" },
      el("td", { text: row.human_steps }), el("td", { text: pct(row.success_probability) }),
      el("td", { text: row.steps.length }),
      el("td", {}, el("span", { class: "bar", style: `width:${Math.max(1, 160 * row.success_probability)}px` })));
    $("#table tbody").append(tr);
  }
  for (const b of ["#tree-svg", "#tree-png", "#tree-dot"]) $(b).disabled = false;
}

async function exportDot() {
  const res = await fetch("/api/retrieve?format=dot", { method: "POST",
    headers: { "Content-Type": "application/json" }, body: JSON.stringify(state.request) });
  if (!res.ok) { $("#tree-error").textContent = (await res.json()).error; return; }
  download("task-tree.dot", await res.blob());
}

// -- recordings ------------------------------------------------------------------------------

async function loadRuns() {
  const data = await api("/api/recordings");
  $("#runs-folder").textContent = data.recordings.length
    ? `${data.recordings.length} recording(s) in ${data.folder}`
    : `no recordings in ${data.folder} yet: \`foonlogic run\` makes one`;
  $("#runs-list").replaceChildren(...data.recordings.map((r) => el("li", { onclick: () => showRun(r.name) },
    el("span", { class: "label", text: r.name }),
    el("div", { class: "muted", text: `${new Date(r.modified * 1000).toLocaleString()} · ${(r.bytes / 1024).toFixed(0)} KiB` }))));
}

async function showRun(name) {
  const box = $("#run");
  box.replaceChildren(el("div", { class: "muted", text: `reading ${name}…` }));
  let r;
  try { r = await api(`/api/recordings/${encodeURIComponent(name)}`); }
  catch (e) { box.replaceChildren(el("div", { class: "error", text: e.message })); return; }
  const table = el("table", { class: "table" }, el("tr", {}, ...["step", "motion", "performer", "planned", "attempts", "outcome"].map((h) => el("th", { text: h }))));
  for (const s of r.steps) table.append(el("tr", {}, el("td", { text: s.step }), el("td", { text: s.motion }),
    el("td", { text: s.performer }), el("td", { text: s.planned_performer }), el("td", { text: s.attempts }), el("td", { text: s.outcome })));
  const props = r.properties || {};
  const settings = ["robot", "human_steps", "seed", "policy", "retries", "method", "level"]
    .filter((k) => props[k] !== undefined && props[k] !== null).map((k) => `${k} ${props[k]}`).join(" · ");
  const graph = el("div", { id: "run-graph", class: "graph" });
  box.replaceChildren(
    el("h3", { text: name }),
    el("div", {}, el("b", { id: "run-status", text: `status: ${r.status}` }),
       el("span", { class: "muted", text: `  goal: ${objectText(r.plan.goal)}; planned success ${pct(r.plan.success_probability)}` })),
    el("div", { class: "muted", text: settings }),
    table,
    ...(r.left && r.left.length ? [el("p", { text: `left undone: ${r.left.map((x) => `${x.step}. ${x.motion} (${x.why})`).join(", ")}` })] : []),
    el("p", { class: "muted", text: `Replay it in rerun's viewer: foonlogic replay ${r.recording || name} --serve` }),
    graph);
  const outcome = Object.fromEntries(r.steps.map((s) => [s.step, s]));
  if (state.runCy) state.runCy.destroy();
  state.runCy = makeGraph(graph, r.plan.graph, (n) => {
    if (n.kind !== "motion") return n.goal ? ["goal"] : [];
    const s = outcome[n.step];
    return [s ? s.performer : n.performer, s && s.outcome !== "done" ? "undone" : "done"];
  });
}

// -- start -----------------------------------------------------------------------------------

function showError(e) { $("#graph-info").textContent = e.message; }

function switchTab(name) {
  document.querySelectorAll(".tab").forEach((t) => t.classList.toggle("active", t.id === name));
  document.querySelectorAll("nav button").forEach((b) => b.classList.toggle("active", b.dataset.tab === name));
  if (name === "runs") loadRuns().catch((e) => { $("#runs-folder").textContent = e.message; });
  if (name === "tree" && state.treeCy) state.treeCy.resize();
  if (name === "browse" && state.cy) state.cy.resize();
}

async function start() {
  document.querySelectorAll("nav button").forEach((b) => b.addEventListener("click", () => switchTab(b.dataset.tab)));
  const s = await api("/api/summary");
  const l3 = s.stats["3"];
  $("#kb-info").textContent = `${s.sources.length} file(s), ${l3.units} units, ${l3.object_nodes} objects at level 3`;
  for (const k of s.kitchens) $("#kitchen").append(el("option", { value: k, text: k }));
  $("#kitchen").append(el("option", { value: "__upload__", text: "an uploaded file…" }));
  for (const r of s.robots) $("#robot").append(el("option", { value: r, text: r }));
  let timer = null;
  $("#search").addEventListener("input", () => {
    clearTimeout(timer);
    timer = setTimeout(() => search($("#search").value, $("#results"), $("#result-info"), (o, li) => {
      document.querySelectorAll("#results li").forEach((x) => x.classList.remove("selected"));
      li.classList.add("selected");
      state.picked = o;
      showNeighbourhood(o).catch(showError);
    }).catch(showError), 120);
  });
  document.querySelectorAll("input[name=level]").forEach((r) => r.addEventListener("change", () => {
    state.level = Number(r.value);
    $("#search").dispatchEvent(new Event("input"));
    if (state.picked) showNeighbourhood(state.picked).catch(showError);
  }));
  let goalTimer = null;
  $("#goal-search").addEventListener("input", () => {
    clearTimeout(goalTimer);
    goalTimer = setTimeout(() => search($("#goal-search").value, $("#goal-results"), null,
      (o) => { chooseGoal(o); $("#goal-results").replaceChildren(); }).catch((e) => { $("#tree-error").textContent = e.message; }), 120);
  });
  $("#kitchen-file").addEventListener("change", async () => {
    const f = $("#kitchen-file").files[0];
    if (!f) return;
    state.upload = await f.text();
    $("#kitchen").value = "__upload__";
    $("#kitchen-info").textContent = `uploaded: ${f.name} (${f.size} bytes)`;
  });
  $("#tree-form").addEventListener("submit", retrieveTree);
  $("#browse-svg").addEventListener("click", () => exportSvg(state.cy, "neighbourhood.svg"));
  $("#browse-png").addEventListener("click", () => exportPng(state.cy, "neighbourhood.png"));
  $("#browse-goal").addEventListener("click", () => { chooseGoal(state.focus); switchTab("tree"); });
  $("#tree-svg").addEventListener("click", () => exportSvg(state.treeCy, "task-tree.svg"));
  $("#tree-png").addEventListener("click", () => exportPng(state.treeCy, "task-tree.png"));
  $("#tree-dot").addEventListener("click", () => exportDot());
  $("#tree-json").addEventListener("click", () => download("task-tree.json",
    new Blob([JSON.stringify(state.tree, null, 2)], { type: "application/json" })));
  document.body.dataset.ready = "1";
}

start().catch((e) => { $("#kb-info").textContent = `cannot reach the API: ${e.message}`; });
