// The page module's parts without a browser: the outbox and its pacing, the
// data -> pixel mapping and the painter, what the page shows, the pointer
// and the keyboard. Run with `node --test tests/js/` (tests/test_page_module.py
// runs it in the default test run).

import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { test } from "node:test";

// page.js as the browser gets it: one ES module, loaded from its text
const source = readFileSync(new URL("../../splinekit/widgets/page.js", import.meta.url));
const page = await import(`data:text/javascript;base64,${source.toString("base64")}`);

// -- a clock and timers the tests move by hand ------------------------------------------
function clock() {
  const timers = [];
  const c = {
    time: 1000,
    now: () => c.time,
    setTimer: (f, ms) => { const t = { f, at: c.time + ms }; timers.push(t); return t; },
    clearTimer: (t) => { const i = timers.indexOf(t); if (i >= 0) timers.splice(i, 1); },
    advance(ms) {
      c.time += ms;
      for (const t of timers.splice(0).filter((t) => t.at <= c.time)) t.f();
    },
  };
  return c;
}

function outbox({ pacing = { in_flight: 2, lost_after_ms: 2000 }, interval = () => 0 } = {}) {
  const sent = [];
  const time = clock();
  const box = page.createOutbox({
    transport: (m) => sent.push({ ...m }), pacing: () => pacing, moveInterval: interval,
    now: time.now, setTimer: time.setTimer, clearTimer: time.clearTimer,
  });
  return { box, sent, time, pacing };
}

const move = (index, x) => ({ type: "move", target: "points", index, xy: [x, 0] });

// -- the outbox and its pacing ----------------------------------------------------------------

test("at most in_flight messages go unanswered; each answer lets the next go", () => {
  const { box, sent } = outbox();
  box.send({ type: "press", target: "points", index: 1 });
  box.send(move(1, 0.5));
  box.send({ type: "release", target: "points", index: 1, xy: [1, 0] });
  assert.deepEqual(sent.map((m) => [m.type, m.seq]), [["press", 1], ["move", 2]]);
  assert.equal(box.inFlight, 2);
  assert.equal(box.unsent, 1);
  box.acknowledged();
  assert.deepEqual(sent.map((m) => m.type), ["press", "move", "release"]);
  assert.equal(box.stats.sent, 3);
  assert.equal(box.stats.acks, 1);
});

test("moves waiting are merged: the newest of a point wins", () => {
  const { box, sent } = outbox({ pacing: { in_flight: 1, lost_after_ms: 2000 } });
  box.send(move(1, 0.1)); // goes
  box.send(move(1, 0.2));
  box.send(move(1, 0.3)); // replaces 0.2
  box.send(move(2, 0.4)); // another point: queued after
  box.send({ type: "mouse", event: "move", x: 1, y: 1 });
  box.send({ type: "mouse", event: "move", x: 2, y: 2 }); // replaces the mouse move
  assert.equal(box.unsent, 3);
  for (let k = 0; k < 4; k++) box.acknowledged();
  assert.deepEqual(sent.map((m) => m.xy ? m.xy[0] : m.x), [0.1, 0.3, 0.4, 2]);
});

test("a control's newest value takes the place of its first unsent one", () => {
  const { box, sent } = outbox({ pacing: { in_flight: 1, lost_after_ms: 2000 } });
  box.send({ type: "press", target: "points", index: 0 });
  box.send({ type: "control", name: "t", value: 0.1 });
  box.send(move(0, 1));
  box.send({ type: "control", name: "t", value: 0.2 });
  box.send({ type: "control", name: "n", value: 5 });
  for (let k = 0; k < 4; k++) box.acknowledged();
  assert.deepEqual(sent.map((m) => [m.type, m.value]),
                   [["press", undefined], ["control", 0.2], ["move", undefined],
                    ["control", 5]]);
});

test("the pacing is the kernel's: read when messages go", () => {
  const { box, sent, pacing } = outbox({ pacing: { in_flight: 1, lost_after_ms: 2000 } });
  for (let k = 0; k < 4; k++) box.send({ type: "press", target: "points", index: k });
  assert.equal(sent.length, 1);
  pacing.in_flight = 3;
  box.pump();
  assert.equal(sent.length, 3);
});

test("messages unanswered for lost_after_ms count as lost", () => {
  const { box, sent, time } = outbox({ pacing: { in_flight: 1, lost_after_ms: 500 } });
  box.send({ type: "press", target: "points", index: 0 });
  box.send({ type: "press", target: "points", index: 1 });
  time.advance(400);
  box.pump();
  assert.equal(sent.length, 1);
  time.advance(200);
  box.pump();
  assert.equal(sent.length, 2);
});

test("moves of a point the page draws itself wait for the interval, or go with the release", () => {
  const { box, sent, time } = outbox({ interval: (target) => (target === "points" ? 100 : null) });
  box.send(move(0, 0.1));
  box.acknowledged();
  box.send(move(0, 0.2)); // 0 ms after the last: waits
  assert.equal(sent.length, 1);
  box.send(move(0, 0.3)); // replaces it while it waits
  time.advance(100);
  assert.deepEqual(sent.map((m) => m.xy[0]), [0.1, 0.3]);
  box.send({ type: "move", target: "keys", index: 0, xy: [0, 0] }); // null: not sent at all
  box.send({ type: "release", target: "keys", index: 0, xy: [0, 0] });
  box.acknowledged();
  assert.deepEqual(sent.map((m) => m.type), ["move", "move", "release"]);
  box.close();
});

test("told there is no kernel it holds the newest of everything, then sends it", () => {
  const { box, sent } = outbox();
  box.setKernel(false);
  box.sendNow({ type: "view", dpr: 1, fit: 1 }); // nobody to tell
  box.send({ type: "press", target: "points", index: 2 });
  box.send(move(2, 0.1));
  box.send(move(2, 0.2));
  assert.equal(sent.length, 0);
  assert.equal(box.unsent, 2);
  box.setKernel(true);
  assert.deepEqual(sent.map((m) => [m.type, m.seq]), [["press", 1], ["move", 2]]);
  assert.equal(sent[1].xy[0], 0.2);
});

test("the page is ahead of an update while its point messages wait or are unanswered", () => {
  const { box } = outbox({ pacing: { in_flight: 1, lost_after_ms: 2000 } });
  assert.equal(box.ahead(0), false);
  box.sendNow({ type: "view", dpr: 2, fit: 1 }); // no point message: not numbered
  assert.equal(box.ahead(0), false);
  box.send(move(0, 0.1)); // seq 1, in flight
  box.send(move(0, 0.2)); // waits
  assert.equal(box.ahead(1), true);
  box.acknowledged(); // seq 2 goes
  assert.equal(box.ahead(1), true); // an update answering 1 is behind
  assert.equal(box.ahead(2), false);
});

// -- geometry ---------------------------------------------------------------------------------

// data x in [0, 10] -> px [50, 550], y in [0, 5] -> px [400, 100] (y down)
const T = [50, 0, 0, -60, 50, 400];
const AXES = { transform: T, clip: [50, 100, 500, 300], limits: [0, 10, 0, 5] };

test("data -> device pixels, and back, held inside the axes' limits", () => {
  assert.deepEqual(page.toPixel(T, 0, 0), [50, 400]);
  assert.deepEqual(page.toPixels(T, [[10, 5], [2, 1]]), [[550, 100], [150, 340]]);
  assert.deepEqual(page.toData(AXES, 150, 340, false), [2, 1]);
  assert.deepEqual(page.toData(AXES, 1000, -50, false), [19, 7.5]);
  assert.deepEqual(page.toData(AXES, 1000, -50, true), [10, 5]);
  assert.deepEqual(page.clampToLimits([10, 0, 5, 0], [-1, 6]), [0, 5]); // either order
  assert.deepEqual(page.clampToLimits(null, [-1, 6]), [-1, 6]);
});

test("W @ P, the projection of 3-D vertices and the weights' bytes", () => {
  const W = { rows: 2, cols: 3, values: new Float64Array([1, 0, 0, 0.25, 0.5, 0.25]) };
  assert.deepEqual(page.weighted(W, [[0, 0], [2, 4], [4, 0]]), [[0, 0], [2, 2]]);
  const M = [2, 0, 0, 0, 0, 2, 0, 0, 0, 0, 1, -1, 0, 0, 0, 1]; // scale x, y by 2, z' = z - 1
  const axes = { projection: M, perspective: true };
  const V = page.project([[0.25, 0.25, 0], [1, 0, 0], [0, 0, 2], [NaN, 0, 0], [3, 4]], axes);
  assert.deepEqual(V.slice(0, 2), [[0.5, 0.5], [NaN, NaN]]); // outside [-1, 1]: left out
  assert.deepEqual(V[2], [NaN, NaN]); // behind the camera (z' > 0)
  assert.deepEqual(V[3], [NaN, NaN]);
  assert.deepEqual(V[4], [3, 4]); // 2-D: as it is
  const bytes = new Uint8Array(17);
  new DataView(bytes.buffer).setFloat64(1, 1.5, true);
  assert.deepEqual([...page.floats(new DataView(bytes.buffer, 1, 8))], [1.5]);
});

// -- what the page shows ------------------------------------------------------------------

const META = { version: 1, width: 600, height: 450, scale: 1, pixels_per_point: 100 / 72,
               axes: [AXES] };
const LINE = { type: "line", zorder: 2, clip: true, color: [0, 0, 0, 1], width: 2,
               dashes: null, dash_offset: 0, cap: "butt", join: "round", marker: null };

function figure() {
  const f = page.createFigure();
  f.takeScene({
    width: 600, height: 450, pick_radius: 10, key_step: [0.1, 0.1],
    targets: [{ name: "points", axes: 0, local: true, addable: true }],
    layers: [{ id: "curve", axes: 0, target: "points", source: "weights", style: LINE },
             { id: "ring", axes: 0, target: "points", source: "selected",
               style: { ...LINE, zorder: 5 } },
             { id: "hull", axes: 0, target: "points", source: "data",
               style: { ...LINE, zorder: 1 } }],
  });
  f.takeWeights({ layers: { curve: [0, 2, 3] } }, new Float64Array([1, 0, 0, 0, 0.5, 0.5]));
  f.takeUpdate({ seq: 0, points: { points: [[0, 0], [2, 4], [4, 0]] },
                 selected: { points: 1 }, visible: { curve: true, ring: true, hull: false },
                 data: { hull: [[0, 0], [null, null], [4, 0]] } }, () => false);
  f.takePicture(META);
  return f;
}

test("a layer's vertices: W @ P, the selected point, or the kernel's data", () => {
  const f = figure();
  const [curve, ring, hull] = ["curve", "ring", "hull"].map(
    (id) => f.layers.find((l) => l.id === id));
  assert.deepEqual(f.vertices(curve), [[0, 0], [3, 2]]);
  assert.deepEqual(f.vertices(ring), [[2, 4]]);
  assert.deepEqual(f.vertices(hull), [[0, 0], [NaN, NaN], [4, 0]]);
  assert.deepEqual(f.layers.map((l) => l.id), ["hull", "curve", "ring"]); // z order
  assert.deepEqual(f.drawn().map((d) => d.layer.id), ["curve", "ring"]); // the hull is hidden
  f.points.points.push([5, 5]); // W no longer in step: the curve waits
  assert.equal(f.vertices(curve), null);
  assert.deepEqual(f.drawn().map((d) => d.layer.id), ["ring"]);
});

test("an update's points replace the page's unless the page is ahead of them", () => {
  const f = figure();
  f.points.points[1] = [9, 9]; // a drag
  f.takeUpdate({ seq: 3, points: { points: [[0, 0], [1, 1], [4, 0]] } }, () => true);
  assert.deepEqual(f.points.points[1], [9, 9]);
  assert.equal(f.updateSeq, 3);
  f.takeUpdate({ seq: 4, points: { points: [[0, 0], [1, 1], [4, 0]] },
                 selected: { points: 2 } }, () => false);
  assert.deepEqual(f.points.points[1], [1, 1]);
  assert.deepEqual(f.kernelSelected(), { points: 2 });
});

test("picking: the nearest point within the radius in points, twice as far for a finger", () => {
  const f = figure(); // point 1 at px (150, 160); radius 13.9 px
  assert.equal(page.pick(f, 160, 160, false).index, 1);
  assert.equal(page.pick(f, 170, 160, false), null);
  assert.equal(page.pick(f, 170, 160, true).index, 1);
  assert.equal(page.pick(f, 20, 20, true), null); // outside the axes
  assert.equal(page.addTarget(f, 300, 300).name, "points");
  assert.equal(page.addTarget(f, 20, 20), null);
});

// -- the painter ----------------------------------------------------------------------------

function recorder() {
  const calls = [];
  const ctx = {
    canvas: { width: 600, height: 450 },
    getTransform: () => ({ a: 1, b: 0, c: 0, d: 1, e: 0, f: 0 }),
  };
  return new Proxy(ctx, {
    get(target, name) {
      if (name in target) return target[name];
      if (name === "calls") return calls;
      return (...args) => calls.push([name, ...args]);
    },
    set(target, name, value) { calls.push([`=${String(name)}`, value]); return true; },
  });
}

test("the painter draws each layer at its device pixels, clipped to its axes", () => {
  const f = figure();
  const ctx = recorder();
  const painter = page.createPainter(ctx, () => recorder());
  f.takeUpdate({ seq: 0, points: { points: [[0, 0], [2, 4], [4, 0]] },
                 visible: { curve: true, hull: true }, selected: {},
                 data: { hull: [[0, 0], [null, null], [10, 5], [0, 5]] } }, () => false);
  painter.paint(f.drawn(), META.pixels_per_point);
  const calls = ctx.calls;
  assert.deepEqual(calls.slice(0, 2), [["setTransform", 1, 0, 0, 1, 0, 0],
                                       ["clearRect", 0, 0, 600, 450]]);
  assert.deepEqual(calls.filter((c) => c[0] === "rect"), [["rect", 50, 100, 500, 300],
                                                          ["rect", 50, 100, 500, 300]]);
  const path = calls.filter((c) => c[0] === "moveTo" || c[0] === "lineTo");
  // the hull first (z order), broken by its NaN row, then the curve W @ P
  assert.deepEqual(path, [["moveTo", 50, 400], ["moveTo", 550, 100], ["lineTo", 50, 100],
                          ["moveTo", 50, 400], ["lineTo", 200, 280]]);
  assert.ok(calls.some((c) => c[0] === "=lineWidth" && c[1] === 2 * 100 / 72));
  assert.equal(calls.filter((c) => c[0] === "stroke").length, 2);
});

test("markers, scatters and texts are placed at their points", () => {
  const ctx = recorder();
  const painter = page.createPainter(ctx, () => recorder());
  const marker = { path: [[1, -1, -1], [2, 1, -1], [2, 0, 1], [79, 0, 0]], face: [1, 0, 0, 1],
                   edge: null, edge_width: 0, join: "miter", cap: "butt" };
  const shown = [
    { layer: { id: "dots", style: { ...LINE, color: null, marker } }, axes: AXES,
      vertices: [[2, 1], [NaN, 1]] },
    { layer: { id: "s", style: { type: "scatter", clip: false, path: marker.path,
                                 sizes: [4], faces: [[0, 0, 1, 1]], edges: [null],
                                 widths: [0], join: "round", cap: "butt" } },
      axes: AXES, vertices: [[10, 0]] },
    { layer: { id: "t", style: { type: "text", clip: false, text: "p0", color: [0, 0, 0, 1],
                                 size: 9, family: "DejaVu Sans", weight: 400,
                                 style: "normal", ha: "left", va: "baseline",
                                 offset: [7, 5], rotation: 0 } },
      axes: AXES, vertices: [[0, 5]] },
  ];
  painter.paint(shown, 2);
  const placed = ctx.calls.filter((c) => c[0] === "setTransform").slice(1).map((c) => c.slice(1));
  assert.deepEqual(placed[0], [1, 0, 0, 1, 150, 340]); // the marker at (2, 1); NaN skipped
  assert.deepEqual(placed[2], [4, 0, 0, 4, 550, 400]); // sqrt(4) pt at 2 px per pt
  assert.ok(ctx.calls.some((c) => c[0] === "translate" && c[1] === 64 && c[2] === 90));
  assert.ok(ctx.calls.some((c) => c[0] === "fillText" && c[1] === "p0"));
});

// -- pointer and keyboard through their input interface ---------------------------------------

function input() {
  const f = figure();
  const sent = [];
  let draws = 0;
  const surface = {
    point: (e) => [e.clientX, e.clientY, e.clientX, e.clientY], // one CSS px per device px
    focus() {}, blur() { surface.blurred = true; }, capture() {}, release() {},
  };
  return { figure: f, sent, surface, draws: () => draws,
           input: { figure: f, send: (m) => sent.push(m), draw: () => { draws += 1; }, surface } };
}

const pointerEvent = (type, x, y, extra = {}) => ({
  type, clientX: x, clientY: y, pointerId: 1, pointerType: "mouse", button: 0,
  preventDefault() {}, ...extra,
});

test("a drag picks a point, moves it in the page, and lets it go held inside the axes", () => {
  const { figure: f, sent, input: i, draws } = input();
  let time = 0;
  const pointer = page.createPointer(i, () => time);
  pointer.down(pointerEvent("pointerdown", 152, 161));
  assert.equal(pointer.dragging, true);
  pointer.move(pointerEvent("pointermove", 250, 220));
  assert.deepEqual(f.points.points[1], [4, 3]);
  pointer.up(pointerEvent("pointerup", 900, 10));
  assert.equal(pointer.dragging, false);
  assert.deepEqual(sent, [
    { type: "press", target: "points", index: 1 },
    { type: "move", target: "points", index: 1, xy: [4, 3] },
    { type: "release", target: "points", index: 1, xy: [10, 5] },
  ]);
  assert.ok(draws() >= 3);
  time = 1000;
  pointer.down(pointerEvent("pointerdown", 302, 300)); // away from every point: nothing
  assert.equal(sent.length, 3);
  pointer.down(pointerEvent("pointerdown", 300, 300)); // twice: a new point there
  assert.deepEqual(sent.at(-1), { type: "add", target: "points", xy: [5, 5 / 3] });
  time = 2000;
  pointer.down(pointerEvent("pointerdown", 50, 400));
  pointer.up(pointerEvent("pointerup", 50, 400));
  pointer.down(pointerEvent("pointerdown", 51, 400)); // a double-click on point 0
  assert.deepEqual(sent.at(-1), { type: "remove", target: "points", index: 0 });
});

test("a press away from the points goes to matplotlib where it turns a 3-D view", () => {
  const { figure: f, sent, input: i } = input();
  f.takeScene({ ...f.scene, forward_mouse: true });
  const pointer = page.createPointer(i, () => 0);
  pointer.down(pointerEvent("pointerdown", 300, 300));
  pointer.move(pointerEvent("pointermove", 310, 300));
  pointer.up(pointerEvent("pointerup", 320, 300));
  assert.deepEqual(sent.map((m) => [m.type, m.event, m.x, m.y]),
                   [["mouse", "press", 300, 150], ["mouse", "move", 310, 150],
                    ["mouse", "release", 320, 150]]);
});

test("the keyboard selects with Tab and moves by the kernel's step, inside the limits", () => {
  const { figure: f, sent, input: i, surface } = input();
  const keys = page.createKeyboard(i);
  const key = (name, extra = {}) => ({ key: name, shiftKey: false, preventDefault() {},
                                       stopPropagation() {}, ...extra });
  keys.focus();
  keys.key(key("Tab"));
  assert.equal(f.selected.points, 2);
  keys.key(key("ArrowUp", { shiftKey: true }));
  assert.deepEqual(f.points.points[2], [4, 1]);
  keys.keyUp(key("ArrowUp"));
  keys.key(key("ArrowLeft"));
  keys.keyUp(key("ArrowLeft"));
  assert.deepEqual(f.points.points[2], [3.9, 1]);
  f.points.points[2] = [10, 4.95];
  keys.key(key("ArrowUp"));
  assert.deepEqual(f.points.points[2], [10, 5]); // held at the top
  keys.key(key("Insert"));
  keys.key(key("Delete"));
  keys.key(key("Escape"));
  assert.equal(surface.blurred, true);
  assert.deepEqual(sent.map((m) => m.type),
                   ["press", "move", "release", "move", "release", "move", "add", "remove"]);
  assert.deepEqual(sent[6].xy, [10 + (10 - 2) / 2, 5 + (5 - 4) / 2]); // beyond the last
  assert.equal(sent[6].after, 2);
});
