// The page module's new parts without a browser: the hull a layer follows,
// the controls' values and readouts, the merging of control messages, the
// lines about the kernel and their timing, the notice's markup, and the
// controls' DOM on a small stand-in document. Run with `node --test tests/js/`.

import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { test } from "node:test";

const source = readFileSync(new URL("../../splinekit/widgets/page.js", import.meta.url));
const page = await import(`data:text/javascript;base64,${source.toString("base64")}`);

function clock() {
  const timers = [];
  const c = {
    time: 1000,
    now: () => c.time,
    setTimer: (f, ms) => { const t = { f, at: c.time + ms }; timers.push(t); return t; },
    clearTimer: (t) => { const i = timers.indexOf(t); if (i >= 0) timers.splice(i, 1); },
    advance(ms) {
      const end = c.time + ms;
      for (;;) { // in time order, timers set by timers included
        const due = timers.filter((t) => t.at <= end).sort((a, b) => a.at - b.at)[0];
        if (!due) break;
        timers.splice(timers.indexOf(due), 1);
        c.time = Math.max(c.time, due.at);
        due.f();
      }
      c.time = end;
    },
    get pending() { return timers.length; },
  };
  return c;
}

// -- the hull a layer follows ------------------------------------------------------------

test("the hull: counter-clockwise from the lowest x (then y), inner points left out", () => {
  assert.deepEqual(page.convexHull([[0, 0], [2, 0], [2, 2], [0, 2], [1, 1]]),
                   [[0, 0], [2, 0], [2, 2], [0, 2]]);
  // a diamond given in another order, with a point inside and a duplicate
  assert.deepEqual(page.convexHull([[1, 0], [0, 1], [1, 2], [2, 1], [1, 1], [0, 1]]),
                   [[0, 1], [1, 0], [2, 1], [1, 2]]);
});

test("the hull drops collinear points and duplicates, as convex_hull_vertices does", () => {
  // points along the square's edges: only its corners are kept
  assert.deepEqual(page.convexHull([[0, 0], [1, 0], [2, 0], [2, 1], [2, 2], [1, 2], [0, 2],
                                    [0, 1]]),
                   [[0, 0], [2, 0], [2, 2], [0, 2]]);
  assert.deepEqual(page.convexHull([[0, 0], [1, 1], [2, 2], [3, 3]]), [[0, 0], [3, 3]]);
  assert.deepEqual(page.convexHull([[1, 1], [1, 1], [0, 0], [2, 0], [2, 0], [1, 2]]),
                   [[0, 0], [2, 0], [1, 2]]);
  assert.deepEqual(page.convexHull([[2, 0], [0, 0], [2, 0]]), [[0, 0], [2, 0]]);
  assert.deepEqual(page.convexHull([[3, 1]]), [[3, 1]]);
  assert.deepEqual(page.convexHull([]), []);
  const P = [[0, 0], [4, 0], [2, 3]];
  page.convexHull(P);
  assert.deepEqual(P, [[0, 0], [4, 0], [2, 3]]); // the points are not moved
});

const LINE = { type: "line", zorder: 2, clip: true, color: [0, 0, 0, 1], width: 1,
               dashes: null, dash_offset: 0, cap: "butt", join: "round", marker: null };
const AXES = { transform: [50, 0, 0, -60, 50, 400], clip: [50, 100, 500, 300],
               limits: [0, 10, 0, 5] };

function figure() {
  const f = page.createFigure();
  f.takeScene({
    targets: [{ name: "points", axes: 0, local: true, addable: false }],
    layers: [{ id: "hull", axes: 0, target: "points", source: "follow", follow: "hull",
               style: { ...LINE, type: "polygon", face: [0, 0, 1, 0.2], zorder: 1 } },
             { id: "ticks", axes: 0, target: "points", source: "data", style: LINE },
             { id: "frame", axes: 0, target: null, source: "data", style: LINE },
             { id: "curve", axes: 0, target: "points", source: "weights", style: LINE }],
  });
  f.takeWeights({ layers: { curve: [0, 1, 4] } }, new Float64Array([0.25, 0.25, 0.25, 0.25]));
  f.takeUpdate({ seq: 0, points: { points: [[0, 0], [4, 0], [2, 1], [2, 3]] },
                 visible: { hull: true, ticks: true, frame: true, curve: true },
                 data: { ticks: [[1, 1]], frame: [[0, 0], [10, 5]] } }, () => false);
  f.takePicture({ version: 1, width: 600, height: 450, scale: 1, pixels_per_point: 1,
                  axes: [AXES] });
  return f;
}

test("a layer that follows the hull takes it from the points the page moves", () => {
  const f = figure();
  const hull = f.layers.find((l) => l.id === "hull");
  assert.deepEqual(f.vertices(hull), [[0, 0], [4, 0], [2, 3]]);
  f.points.points[2] = [5, 1]; // a drag: the hull follows at once
  assert.deepEqual(f.vertices(hull), [[0, 0], [4, 0], [5, 1], [2, 3]]);
  assert.deepEqual(f.drawn().map((d) => d.layer.id), ["hull", "ticks", "frame", "curve"]);
});

test("a kernel gone: its layers that follow the points are hidden, the page's stay", () => {
  const f = figure();
  f.gone = true;
  assert.deepEqual(f.drawn().map((d) => d.layer.id), ["hull", "frame", "curve"]);
  assert.equal(f.isVisible(f.layers.find((l) => l.id === "ticks")), false);
  f.gone = false;
  assert.deepEqual(f.drawn().map((d) => d.layer.id), ["hull", "ticks", "frame", "curve"]);
});

test("the points after a release: a copy with the point let go in its place", () => {
  const P = [[0, 0], [1, 1]];
  const after = page.releasedPoints(P, 1, [2, 3]);
  assert.deepEqual(after, [[0, 0], [2, 3]]);
  assert.deepEqual(P, [[0, 0], [1, 1]]);
  assert.notEqual(after[0], P[0]);
});

// -- values and readouts ------------------------------------------------------------------

test("a readout as Python formats it: .Nf rounds a tie to even, d a whole number", () => {
  assert.equal(page.formatValue(".2f", 0.4), "0.40");
  assert.equal(page.formatValue(".2f", 0.125), "0.12"); // an exact tie: to even
  assert.equal(page.formatValue(".2f", 0.375), "0.38");
  assert.equal(page.formatValue(".2f", 0.135), "0.14"); // 0.1350000000000000088...
  assert.equal(page.formatValue(".0f", 2.5), "2");
  assert.equal(page.formatValue(".0f", 3.5), "4");
  assert.equal(page.formatValue(".3f", -0.0001), "-0.000");
  assert.equal(page.formatValue(".1f", 12), "12.0");
  assert.equal(page.formatValue("d", 7), "7");
  assert.equal(page.formatValue("d", -3), "-3");
  // no format: as many digits as the step has
  assert.equal(page.formatValue(undefined, 0.5, 0.05), "0.50");
  assert.equal(page.formatValue(undefined, 3, 1), "3");
  assert.equal(page.stepDigits(1e-7), 7);
  assert.equal(page.stepDigits(2.5e-7), 8);
  assert.equal(page.stepDigits(undefined), 2);
});

test("an input's value in the values trait's JSON form, for each kind", () => {
  assert.equal(page.readValue({ kind: "slider" }, "0.35"), 0.35);
  assert.equal(page.readValue({ kind: "int-slider" }, "4"), 4);
  assert.equal(page.readValue({ kind: "menu" }, [2]), 2);
  assert.equal(page.readValue({ kind: "menu" }, "1"), 1);
  assert.deepEqual(page.readValue({ kind: "multi" }, [0, 2]), [0, 2]);
  assert.equal(page.readValue({ kind: "checkbox" }, true), true);
  assert.equal(page.readValue({ kind: "toggle" }, 1), 1);
});

test("controls stack in columns by group number, in their order within one", () => {
  const specs = [{ name: "a", kind: "slider", group: 1 }, { name: "b", kind: "menu", group: 0 },
                 { name: "c", kind: "checkbox", group: 1 }, { name: "d", kind: "readout" }];
  assert.deepEqual(page.groupControls(specs).map((g) => g.map((s) => s.name)),
                   [["b", "d"], ["a", "c"]]);
  assert.deepEqual(page.controlSpecs({ t: "IPY_MODEL_1" }), []); // not a list: no controls
  assert.deepEqual(page.controlSpecs([{ name: "t" }, null, { kind: "menu" }]), [{ name: "t" }]);
});

test("the arrows move between toggle buttons, round the ends", () => {
  assert.equal(page.toggleStep("ArrowRight", 0, 3), 1);
  assert.equal(page.toggleStep("ArrowDown", 2, 3), 0);
  assert.equal(page.toggleStep("ArrowLeft", 0, 3), 2);
  assert.equal(page.toggleStep("ArrowUp", 1, 3), 0);
  assert.equal(page.toggleStep("End", 0, 3), 2);
  assert.equal(page.toggleStep("Home", 2, 3), 0);
  assert.equal(page.toggleStep("a", 0, 3), null);
});

// -- control messages, merged -------------------------------------------------------------

test("consecutive control messages of one name merge: the newest value wins", () => {
  const queue = [];
  page.enqueue(queue, { type: "control", name: "t", value: 0.1 });
  page.enqueue(queue, { type: "control", name: "t", value: 0.2 });
  page.enqueue(queue, { type: "control", name: "n", value: 3 });
  page.enqueue(queue, { type: "control", name: "t", value: 0.3 });
  page.enqueue(queue, { type: "control", name: "n", value: 4 });
  assert.deepEqual(queue.map((m) => [m.name, m.value]), [["t", 0.3], ["n", 4]]);
});

test("a slider dragged fast sends at most in_flight values at a time, the newest last", () => {
  const sent = [];
  const box = page.createOutbox({
    transport: (m) => sent.push(m), pacing: () => ({ in_flight: 2, lost_after_ms: 2000 }),
    moveInterval: () => 0, now: () => 0, setTimer: () => null, clearTimer: () => {},
  });
  for (let k = 1; k <= 20; k++) box.send({ type: "control", name: "t", value: k / 20 });
  assert.deepEqual(sent.map((m) => m.value), [0.05, 0.1]);
  box.acknowledged();
  box.acknowledged();
  assert.deepEqual(sent.map((m) => m.value), [0.05, 0.1, 1]);
});

test("a transport that finds the kernel gone stops the outbox at once", () => {
  const sent = [];
  let box = null;
  box = page.createOutbox({
    transport: (m) => { sent.push(m); box.setKernel(false); },
    pacing: () => ({ in_flight: 3, lost_after_ms: 2000 }),
    moveInterval: () => 0, now: () => 0, setTimer: () => null, clearTimer: () => {},
  });
  box.send({ type: "press", target: "p", index: 0 });
  box.send({ type: "press", target: "p", index: 1 });
  assert.equal(sent.length, 1);
  assert.equal(box.unsent, 1);
});

// -- the lines about the kernel ------------------------------------------------------------

test("unanswered for lost_after_ms: waiting; for three times that: gone", () => {
  assert.equal(page.kernelLine(null, 99999, 2000), null);
  assert.equal(page.kernelLine(0, 1999, 2000), null);
  assert.equal(page.kernelLine(0, 2000, 2000), "waiting");
  assert.equal(page.kernelLine(0, 5999, 2000), "waiting");
  assert.equal(page.kernelLine(0, 6000, 2000), "gone");
});

function watch(lost = 2000) {
  const time = clock();
  const lines = [];
  const w = page.createKernelWatch({ lostAfter: () => lost, changed: (l) => lines.push(l),
                                     now: time.now, setTimer: time.setTimer,
                                     clearTimer: time.clearTimer });
  return { w, time, lines };
}

test("the watch says waiting at 2 s and gone at 6 s on its own timers", () => {
  const { w, time, lines } = watch();
  w.sent();
  time.advance(500);
  w.sent(); // a later message: the clock runs from the first unanswered one
  time.advance(1499);
  assert.deepEqual(lines, []);
  time.advance(1);
  assert.deepEqual(lines, ["waiting"]);
  assert.equal(w.line, "waiting");
  time.advance(3999);
  assert.deepEqual(lines, ["waiting"]);
  time.advance(1);
  assert.deepEqual(lines, ["waiting", "gone"]);
  time.advance(60000);
  assert.deepEqual(lines, ["waiting", "gone"]); // gone stays
  assert.equal(time.pending, 0);
  w.answered(); // a late answer: the kernel is back
  assert.deepEqual(lines, ["waiting", "gone", null]);
});

test("an answer clears the line and stops the clock; a failed send is gone at once", () => {
  const { w, time, lines } = watch();
  w.sent();
  time.advance(2500);
  w.answered();
  assert.deepEqual(lines, ["waiting", null]);
  assert.equal(time.pending, 0);
  time.advance(10000);
  assert.deepEqual(lines, ["waiting", null]);
  w.sent(); // a new message: a new clock
  time.advance(1000);
  w.answered();
  time.advance(10000);
  assert.deepEqual(lines, ["waiting", null]);
  w.failed();
  assert.deepEqual(lines, ["waiting", null, "gone"]);
  assert.equal(w.line, "gone");
  w.close();
});

test("the page's lines in the figure's language, English where a word is missing", () => {
  const german = { [page.LINES.gone]: "Der Kernel dieser Abbildung ist weg." };
  assert.equal(page.translate(german, page.LINES.gone), "Der Kernel dieser Abbildung ist weg.");
  assert.equal(page.translate(german, page.LINES.waiting), page.LINES.waiting);
  assert.equal(page.translate(null, page.LINES.waiting), page.LINES.waiting);
  assert.match(page.LINES.waiting, /^Waiting for the kernel/);
  assert.match(page.LINES.gone, /^This figure's kernel is gone/);
});

// -- the notice's markup -------------------------------------------------------------------

test("a notice keeps a, b and i and text; nothing else of its markup", () => {
  const nodes = page.parseNotice(
    'The ticks follow the points in <b>Jupyter</b>: <a href="https://x.org/l?a=1&amp;b=2" ' +
    'onclick="steal()">open <i>this</i> lesson</a>.');
  assert.deepEqual(nodes, [
    "The ticks follow the points in ", { tag: "b", children: ["Jupyter"] }, ": ",
    { tag: "a", href: "https://x.org/l?a=1&b=2",
      children: ["open ", { tag: "i", children: ["this"] }, " lesson"] }, "."]);
  const bad = page.parseNotice('<img src=x onerror="steal()"><script>steal()</script>' +
                               '<a href="javascript:steal()">x</a> <div>&lt;b&gt; &#228;</div>' +
                               "<style>p{}</style>");
  assert.deepEqual(bad, [{ tag: "a", children: ["x"] }, " ", "<b> \u00e4"]);
  assert.equal(page.noticeText(page.parseNotice("<b>a<i>b</b>c</i>d")), "abcd");
  assert.deepEqual(page.parseNotice(""), []);
});

// -- the controls in a stand-in document -----------------------------------------------------

class FakeElement {
  constructor(doc, tag) {
    Object.assign(this, { ownerDocument: doc, tagName: tag.toUpperCase(), children: [],
                          parentNode: null, attributes: {}, dataset: {}, listeners: {},
                          className: "", hidden: false, style: {}, text: "", html: "" });
  }
  get classList() {
    const names = () => this.className.split(" ").filter(Boolean);
    return {
      add: (c) => { if (!names().includes(c)) this.className = [...names(), c].join(" "); },
      contains: (c) => names().includes(c),
      toggle: (c, on) => { this.className = names().filter((n) => n !== c)
        .concat(on ? [c] : []).join(" "); },
    };
  }
  append(...nodes) {
    for (let node of nodes) {
      if (typeof node === "string") node = this.ownerDocument.createTextNode(node);
      if (node.parentNode) { // moved: a browser takes the focus from what it holds
        node.parentNode.children.splice(node.parentNode.children.indexOf(node), 1);
        if (node.contains(this.ownerDocument.activeElement)) this.ownerDocument.activeElement = null;
      }
      node.parentNode = this;
      this.children.push(node);
    }
  }
  replaceChildren(...nodes) {
    for (const child of this.children) child.parentNode = null;
    this.children = [];
    this.append(...nodes);
  }
  insertBefore(node, before) {
    if (node.parentNode) { // moved: a browser takes the focus from what it holds
      node.parentNode.children.splice(node.parentNode.children.indexOf(node), 1);
      if (node.contains(this.ownerDocument.activeElement)) this.ownerDocument.activeElement = null;
    }
    node.parentNode = this;
    const at = before ? this.children.indexOf(before) : -1;
    if (at < 0) this.children.push(node); else this.children.splice(at, 0, node);
    return node;
  }
  remove() {
    if (!this.parentNode) return;
    this.parentNode.children.splice(this.parentNode.children.indexOf(this), 1);
    this.parentNode = null;
  }
  get lastChild() { return this.children[this.children.length - 1] || null; }
  contains(node) {
    for (let n = node; n; n = n.parentNode) if (n === this) return true;
    return false;
  }
  get textContent() {
    return this.tagName === "#TEXT" ? this.text : this.children.map((c) => c.textContent).join("");
  }
  set textContent(text) {
    this.children = [];
    if (text) this.append(String(text));
  }
  get innerHTML() { return this.html; }
  set innerHTML(html) { this.html = html; this.children = []; }
  get options() { return this.children.filter((c) => c.tagName === "OPTION"); }
  setAttribute(name, value) { this.attributes[name] = String(value); }
  getAttribute(name) { return this.attributes[name] ?? null; }
  addEventListener(type, f) { (this.listeners[type] ||= []).push(f); }
  removeEventListener(type, f) {
    const list = this.listeners[type] || [];
    if (list.includes(f)) list.splice(list.indexOf(f), 1);
  }
  fire(type, extra = {}) {
    const event = { type, target: this, defaultPrevented: false, ...extra,
                    preventDefault() { event.defaultPrevented = true; } };
    for (const f of [...(this.listeners[type] || [])]) f(event);
    return event;
  }
  focus() { this.ownerDocument.activeElement = this; }
  find(predicate) {
    for (const child of this.children) {
      if (predicate(child)) return child;
      const inner = child.find(predicate);
      if (inner) return inner;
    }
    return null;
  }
  findAll(predicate, into = []) {
    for (const child of this.children) {
      if (predicate(child)) into.push(child);
      child.findAll(predicate, into);
    }
    return into;
  }
}

function fakeDocument() {
  const doc = {
    activeElement: null,
    createElement: (tag) => new FakeElement(doc, tag),
    createTextNode(text) { const n = new FakeElement(doc, "#text"); n.text = text; return n; },
  };
  const events = new FakeElement(doc, "#document");
  doc.addEventListener = events.addEventListener.bind(events);
  doc.removeEventListener = events.removeEventListener.bind(events);
  doc.fire = events.fire.bind(events);
  return doc;
}

const SPECS = [
  { name: "t", kind: "slider", label: "t", min: 0, max: 1, step: 0.01, format: ".2f", group: 0 },
  { name: "n", kind: "int-slider", label: "n", min: 1, max: 9, step: 1, format: "d", group: 0 },
  { name: "basis", kind: "menu", label: "basis", options: ["B-spline", "Bézier"], group: 1 },
  { name: "show", kind: "multi", label: "show", options: ["a", "b", "c"], group: 1 },
  { name: "hull", kind: "checkbox", label: "hull", group: 1 },
  { name: "mode", kind: "toggle", label: "", options: ["move", "add", "remove"], group: 2 },
  { name: "table", kind: "readout", label: "", group: 2, points: true },
];
const VALUES = { t: 0.4, n: 3, basis: 1, show: [0, 2], hull: true, mode: 0,
                 table: "<table><tr><td>1</td></tr></table>" };

function controls() {
  const doc = fakeDocument();
  const told = [];
  const made = page.createControls(doc, {
    moved: (name, value) => told.push(["moved", name, value]),
    set: (name, value) => told.push(["set", name, value]),
  });
  made.build(SPECS, VALUES);
  const box = (name) => made.root.find((e) => e.dataset.name === name);
  const part = (name, tag) => box(name).find((e) => e.tagName === tag);
  return { doc, told, made, box, part };
}

test("the controls' DOM: columns of labelled controls showing the values", () => {
  const { made, told, box, part } = controls();
  assert.equal(made.root.className, "splinekit-controls");
  const columns = made.root.children;
  assert.deepEqual(columns.map((c) => c.className), ["splinekit-group", "splinekit-group",
                                                     "splinekit-group"]);
  assert.deepEqual(columns.map((c) => c.children.map((e) => e.dataset.name)),
                   [["t", "n"], ["basis", "show", "hull"], ["mode", "table"]]);
  assert.deepEqual(SPECS.map((s) => box(s.name).dataset.kind), SPECS.map((s) => s.kind));
  assert.ok(SPECS.every((s) => box(s.name).classList.contains("splinekit-control")));
  const range = part("t", "INPUT");
  assert.deepEqual([range.type, range.min, range.max, range.step, range.value],
                   ["range", "0", "1", "0.01", "0.4"]);
  assert.equal(box("t").find((e) => e.className === "splinekit-label").textContent, "t");
  assert.equal(box("t").find((e) => e.className === "splinekit-readout").textContent, "0.40");
  assert.equal(box("n").find((e) => e.className === "splinekit-readout").textContent, "3");
  assert.deepEqual(part("basis", "SELECT").options.map((o) => [o.textContent, o.selected]),
                   [["B-spline", false], ["Bézier", true]]);
  assert.equal(part("show", "SELECT").multiple, true);
  assert.deepEqual(part("show", "SELECT").options.map((o) => o.selected), [true, false, true]);
  const check = box("hull").find((e) => e.tagName === "LABEL");
  assert.equal(check.children[0].type, "checkbox");
  assert.equal(check.children[0].checked, true);
  assert.equal(check.textContent, "hull");
  const buttons = box("mode").findAll((e) => e.tagName === "BUTTON");
  assert.deepEqual(buttons.map((b) => [b.textContent, b.getAttribute("aria-pressed")]),
                   [["move", "true"], ["add", "false"], ["remove", "false"]]);
  const html = box("table").find((e) => e.className === "splinekit-readout-html");
  assert.equal(html.innerHTML, VALUES.table);
  assert.deepEqual(made.values(), VALUES);
  assert.deepEqual(told, []); // showing values tells nobody
});

test("a slider sends while it moves and sets the value when let go; menus do both", () => {
  const { told, part, box, made } = controls();
  const range = part("t", "INPUT");
  range.value = "0.55";
  range.fire("input");
  range.value = "0.6";
  range.fire("input");
  range.fire("change");
  assert.deepEqual(told, [["moved", "t", 0.55], ["moved", "t", 0.6], ["set", "t", 0.6]]);
  assert.equal(box("t").find((e) => e.className === "splinekit-readout").textContent, "0.60");
  told.length = 0;
  const menu = part("basis", "SELECT");
  menu.options[0].selected = true;
  menu.options[1].selected = false;
  menu.fire("change");
  const multi = part("show", "SELECT");
  multi.options[1].selected = true;
  multi.fire("change");
  const check = part("hull", "LABEL").children[0];
  check.checked = false;
  check.fire("change");
  assert.deepEqual(told, [["moved", "basis", 0], ["set", "basis", 0],
                          ["moved", "show", [0, 1, 2]], ["set", "show", [0, 1, 2]],
                          ["moved", "hull", false], ["set", "hull", false]]);
  assert.deepEqual(made.values(), { ...VALUES, t: 0.6, basis: 0, show: [0, 1, 2], hull: false });
});

test("toggle buttons: a click presses one, the arrows move the focus and press", () => {
  const { told, box, doc } = controls();
  const buttons = box("mode").findAll((e) => e.tagName === "BUTTON");
  buttons[2].fire("click");
  assert.deepEqual(buttons.map((b) => b.getAttribute("aria-pressed")), ["false", "false", "true"]);
  const key = buttons[2].fire("keydown", { key: "ArrowRight" });
  assert.equal(key.defaultPrevented, true);
  assert.equal(doc.activeElement, buttons[0]);
  buttons[0].fire("click"); // pressed already: nothing new
  assert.deepEqual(told, [["moved", "mode", 2], ["set", "mode", 2],
                          ["moved", "mode", 0], ["set", "mode", 0]]);
  assert.equal(buttons[0].fire("keydown", { key: "x" }).defaultPrevented, false);
});

test("a slider the pointer holds keeps its value; the kernel's shows when let go unmoved", () => {
  const { made, part, doc, told } = controls();
  const range = part("t", "INPUT");
  range.fire("pointerdown");
  made.show({ ...VALUES, t: 0.9, n: 5 });
  assert.equal(range.value, "0.4"); // held
  assert.equal(part("n", "INPUT").value, "5"); // the others take it
  doc.fire("pointerup");
  assert.equal(range.value, "0.9"); // let go without a move: the kernel's value
  range.fire("pointerdown");
  made.show({ ...VALUES, t: 0.1 });
  range.value = "0.7";
  range.fire("input");
  doc.fire("pointerup");
  range.fire("change");
  assert.equal(range.value, "0.7"); // moved: the student's value stays, and is set
  assert.deepEqual(told, [["moved", "t", 0.7], ["set", "t", 0.7]]);
  made.show({ ...VALUES, t: 0.2 }); // not held: the kernel's value shows
  assert.equal(range.value, "0.2");
  assert.equal(made.values().t, 0.2);
});

test("new specs rebuild only what changed, and the focus stays on its control", () => {
  const { made, part, box, doc } = controls();
  const range = part("t", "INPUT");
  const menu = part("basis", "SELECT");
  range.focus();
  made.build(SPECS, VALUES); // the same specs: nothing moves
  assert.equal(part("t", "INPUT"), range);
  const next = SPECS.map((s) => (s.name === "basis" ? { ...s, disabled: true }
                                 : s.name === "t" ? { ...s, group: 3 } : s));
  made.build(next, { ...VALUES, basis: 0 });
  assert.equal(part("t", "INPUT"), range); // the same input, now in the last column
  assert.equal(made.root.children.at(-1).children[0], box("t"));
  assert.equal(doc.activeElement, range); // focus given back after the move
  const disabled = part("basis", "SELECT");
  assert.notEqual(disabled, menu);
  assert.equal(disabled.disabled, true);
  assert.equal(box("basis").classList.contains("disabled"), true);
  assert.deepEqual(disabled.options.map((o) => o.selected), [true, false]);
  made.build([], {});
  assert.equal(made.root.hidden, true);
  assert.deepEqual(made.values(), {});
});

test("a new spec of one control leaves the others where they are (a held slider stays held)", () => {
  const { made, box } = controls();
  const held = box("n"); // below "t", whose range changes: a new "t" takes its place
  const column = held.parentNode;
  let parent = column;
  let moves = 0;
  Object.defineProperty(held, "parentNode", {
    get: () => parent, set: (p) => { if (p !== parent) moves += 1; parent = p; },
  });
  const before = box("t");
  const next = SPECS.map((s) => (s.name === "t" ? { ...s, max: 2 } : s));
  made.build(next, VALUES);
  assert.notEqual(box("t"), before);
  assert.equal(box("n"), held);
  assert.equal(held.parentNode, column);
  assert.equal(moves, 0); // never out of the page, not even for a moment
  assert.ok(made.root.children.includes(column));
});

test("the message line and the note: hidden when empty, the page's line before the notice", () => {
  const doc = fakeDocument();
  const lines = page.createLines(doc);
  assert.equal(lines.message.className, "splinekit-message");
  assert.equal(lines.message.hidden, true);
  lines.showMessage({ text: "point 3 is outside the axes", error: true });
  assert.equal(lines.message.textContent, "point 3 is outside the axes");
  assert.equal(lines.message.classList.contains("error"), true);
  assert.equal(lines.message.hidden, false);
  lines.showMessage({ text: "", error: false });
  assert.equal(lines.message.hidden, true);
  assert.equal(lines.message.classList.contains("error"), false);
  assert.equal(lines.note.className, "splinekit-note");
  lines.showNote(null, 'Follows in <a href="https://x.org">Jupyter</a><script>x</script>');
  assert.equal(lines.note.textContent, "Follows in Jupyter");
  const link = lines.note.find((e) => e.tagName === "A");
  assert.equal(link.getAttribute("href"), "https://x.org");
  assert.equal(lines.note.hidden, false);
  lines.showNote(page.LINES.waiting, "the notice");
  assert.equal(lines.note.textContent, page.LINES.waiting);
  lines.showNote(null, "");
  assert.equal(lines.note.hidden, true);
});
