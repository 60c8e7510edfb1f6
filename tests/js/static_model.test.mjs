// The static model (splinekit/widgets/static_model.js) without a browser:
// points added and removed on a page without a kernel, where the kernel
// puts them, with the kernel's patch for the new count; the refusals and
// the notes where the tables hold no answer; the state's packed parts.
// Run with `node --test tests/js/` (tests/test_page_module.py runs it; the
// kernel's side of the same steps: tests/test_saved_counts.py).

import assert from "node:assert/strict";
import { readFileSync } from "node:fs";
import { test } from "node:test";
import { deflateSync } from "node:zlib";

const source = readFileSync(new URL("../../splinekit/widgets/static_model.js", import.meta.url));
const statics = await import(`data:text/javascript;base64,${source.toString("base64")}`);

const b64 = (/** @type {number[]} */ values) =>
  Buffer.from(new Float64Array(values).buffer).toString("base64");
/** the identity of n points (a polygon's W) */
const identity = (/** @type {number} */ n) =>
  Array.from({ length: n * n }, (_, k) => (Math.floor(k / n) === k % n ? 1 : 0));

const CONTROLS = (/** @type {number} */ count) => [
  { name: "kind", kind: "menu", label: "curve", options: ["a", "b"], disabled: false },
  { name: "t", kind: "slider", label: "t", min: 0, max: count - 1, step: 0.5, disabled: false },
  { name: "selected", kind: "int-slider", label: "point", min: 0, max: count - 1, step: 1,
    disabled: false },
];

/** A saved figure of three points: a polygon drawn as W @ P, a readout the kernel
 * writes (following the points), tables with the counts 2 and 4 (and 4 under kind b). */
function figure() {
  const points = [[0, 0], [2, 0], [2, 2]];
  const pick = (/** @type {number} */ i) => (i === 0 ? {}
    : { update: { selected: { points: i } }, values: { selected: i } });
  const count = (/** @type {number} */ n, /** @type {number} */ matrix, kind = 0) => ({
    controls: CONTROLS(n), values: { t: (n - 1) / 2, ...(kind ? { kind } : {}) },
    weights: { polygon: matrix }, weights_index: { layers: { polygon: [0, n, n] } },
  });
  return {
    _bytes: ["image", "weights"],
    image: "", image_meta: { version: 1, width: 10, height: 10 },
    weights: b64(identity(3)), weights_index: { layers: { polygon: [0, 3, 3] }, version: 1 },
    scene: {
      layers: [{ id: "polygon", source: "weights", target: "points" },
               { id: "readout", source: "data", target: "points" }],
      targets: [{ name: "points", axes: 0, local: true, addable: true }],
    },
    update: { seq: 0, points: { points }, selected: { points: 0 },
              visible: { polygon: true, readout: true }, data: { readout: [[0, 1]] } },
    points: { points }, controls: CONTROLS(3), values: { kind: 0, t: 1, selected: 0 },
    message: { text: "", error: false }, notice: "", words: {},
    tables: {
      images: [], matrices: [b64(identity(2)), b64(identity(4))],
      entries: [{ set: { kind: 1 }, patch: { values: { kind: 1 } } },
                { set: { t: 0.5 }, patch: { values: { t: 0.5 } } },
                { set: { selected: 2 }, patch: pick(2) }],
      stops: {}, steps: {}, follows: { controls: [], background: false }, coordinates: {},
      picks: { points: [0, 1, 2].map(pick) },
      counts: { points: { selector: "selected", sets: [
        { set: {}, count: 3, step: 1, add: "insert", remove: "one",
          patches: { 2: count(2, 0), 4: count(4, 1) },
          fewest: { count: 2, patch: { message: { text: "needs at least 2 points", error: true } } },
          left_out: [5] },
        { set: { kind: 1 }, count: 3, step: 1, add: "insert", remove: "one",
          patches: { 4: count(4, 1, 1) } },
      ] } },
    },
  };
}

/** The model of a state and a way to send it the page's messages, answered at once. */
async function model(state = figure()) {
  const m = statics.createStaticModel(state, {
    defer: (f) => f(), launch: [{ label: "Jupyter", href: "https://lab.example/x" }],
  });
  await m.ready;
  let seq = 0;
  const send = async (/** @type {any} */ content) => {
    m.send({ ...content, seq: ++seq });
    await new Promise((resolve) => setTimeout(resolve, 0));
  };
  const setValues = async (/** @type {any} */ values) => {
    m.set("values", { ...m.get("values"), ...values });
    m.save_changes();
    await new Promise((resolve) => setTimeout(resolve, 0));
  };
  const W = () => Array.from(new Float64Array(m.get("weights").buffer));
  return { m, send, setValues, W };
}

// -- the kernel's rules, as the page makes them ---------------------------------------------

test("a new point goes into the nearest edge, before the first or after the last point", () => {
  const P = [[0, 0], [2, 0], [2, 2]];
  assert.equal(statics.insertion(P, [1, 0.2]), 1);
  assert.equal(statics.insertion(P, [2.2, 1]), 2);
  assert.equal(statics.insertion(P, [-1, 0]), 0); // beyond the first point along its edge
  assert.equal(statics.insertion(P, [2, 3]), 3); // beyond the last
  assert.equal(statics.insertion(P, [0.5, -0.1]), 1); // beside the first edge, not beyond it
  assert.equal(statics.insertion([[1, 1], [1, 1], [3, 1]], [2, 1.5]), 2); // an edge of length 0
});

test("a removal takes one point, or a joint with its handles; a handle alone none", () => {
  assert.deepEqual(statics.removal("one", 5, 3), [3]);
  assert.deepEqual(statics.removal("joint", 7, 0), [0, 1, 2]);
  assert.deepEqual(statics.removal("joint", 7, 3), [2, 3, 4]);
  assert.deepEqual(statics.removal("joint", 7, 6), [4, 5, 6]);
  assert.equal(statics.removal("joint", 7, 4), null);
  assert.equal(statics.removal("other", 7, 3), null);
});

// -- adding and removing ---------------------------------------------------------------------

test("a double-click adds a point where the kernel would, with the new count's W", async () => {
  const { m, send, W } = await model();
  await send({ type: "add", target: "points", xy: [1, -0.1] });
  assert.deepEqual(m.get("update").points.points, [[0, 0], [1, -0.1], [2, 0], [2, 2]]);
  assert.deepEqual(m.get("points").points, m.get("update").points.points);
  assert.deepEqual(W(), identity(4));
  assert.deepEqual(m.get("weights_index").layers, { polygon: [0, 4, 4] });
  // the new point selected, the selector's range and t as the kernel sent them
  assert.equal(m.get("update").selected.points, 1);
  assert.equal(m.get("values").selected, 1);
  assert.equal(m.get("values").t, 1.5);
  assert.equal(m.get("controls").find((c) => c.name === "selected").max, 3);
  // the kernel's readout follows the points: hidden, and the note says where
  assert.equal(m.get("update").visible.readout, false);
  assert.ok(!("readout" in m.get("update").data));
  assert.match(m.get("notice"), /This layer follows the points in Jupyter/);
  assert.doesNotMatch(m.get("notice"), /works in Jupyter/);
});

test("the Insert key adds after the point it names; removing one goes back", async () => {
  const { m, send, W } = await model();
  await send({ type: "add", target: "points", xy: [3, 3], after: 2 });
  assert.deepEqual(m.get("update").points.points, [[0, 0], [2, 0], [2, 2], [3, 3]]);
  assert.equal(m.get("values").selected, 3);
  await send({ type: "remove", target: "points", index: 1 });
  assert.deepEqual(m.get("update").points.points, [[0, 0], [2, 2], [3, 3]]);
  assert.deepEqual(W(), identity(3)); // the saved count: the saved W
  assert.equal(m.get("values").t, 1);
  // the selection as the kernel's: the point after the removed one, from the picks
  assert.equal(m.get("update").selected.points, 1);
  assert.equal(m.get("values").selected, 1);
  assert.equal(m.get("controls").find((c) => c.name === "selected").max, 2);
});

test("the fewest points: the kernel's message, and the points stay", async () => {
  const { m, send } = await model();
  await send({ type: "remove", target: "points", index: 2 });
  assert.equal(m.get("update").points.points.length, 2);
  assert.deepEqual(m.get("update").selected.points, 1); // the last one left
  await send({ type: "remove", target: "points", index: 0 });
  assert.equal(m.get("update").points.points.length, 2);
  assert.deepEqual(m.get("message"), { text: "needs at least 2 points", error: true });
  await send({ type: "press", target: "points", index: 0 }); // the next input clears it
  assert.deepEqual(m.get("message"), { text: "", error: false });
  assert.equal(m.get("values").selected, 0);
});

test("a count the tables do not hold: nothing changes, the note says it works in Jupyter",
     async () => {
  const { m, send } = await model();
  await send({ type: "add", target: "points", xy: [3, 3] });
  const before = structuredClone(m.get("update"));
  await send({ type: "add", target: "points", xy: [4, 4] });
  assert.deepEqual(m.get("update").points, before.points);
  assert.match(m.get("notice"), /Adding and removing points works in Jupyter: <a href="https:\/\/lab\.example\/x">/);
  await send({ type: "remove", target: "points", index: 3 }); // a removal goes again
  assert.doesNotMatch(m.get("notice"), /works in Jupyter/);
});

test("with another count, a menu the counts were recorded under applies; the others wait",
     async () => {
  const { m, send, setValues } = await model();
  await send({ type: "add", target: "points", xy: [3, 3] });
  await setValues({ t: 0.5 }); // t with four points: the kernel's alone
  assert.equal(m.get("values").t, 1.5);
  assert.match(m.get("notice"), /<b>t<\/b> with points added or removed follows in Jupyter/);
  await setValues({ kind: 1 }); // kind b at four points: held
  assert.equal(m.get("values").kind, 1);
  assert.doesNotMatch(m.get("notice"), /<b>t<\/b>/);
  await setValues({ selected: 0 }); // the selector selects
  assert.equal(m.get("update").selected.points, 0);
  await send({ type: "remove", target: "points", index: 3 }); // kind b at three: its entry
  assert.equal(m.get("values").kind, 1);
  await send({ type: "remove", target: "points", index: 2 }); // kind b at two: not held
  assert.equal(m.get("update").points.points.length, 3);
  assert.match(m.get("notice"), /works in Jupyter/);
});

test("a control set at the saved count that the counts do not hold goes back on an add",
     async () => {
  const { m, send, setValues } = await model();
  await setValues({ t: 0.5 });
  assert.equal(m.get("values").t, 0.5);
  await send({ type: "add", target: "points", xy: [3, 3] });
  assert.equal(m.get("update").points.points.length, 4);
  assert.equal(m.get("values").t, 1.5); // the count's, from the saved t
  assert.match(m.get("notice"),
               /<b>t<\/b> went back to 1: with points added or removed it follows in Jupyter/);
});

test("a press after the point selector moved selects the pressed point", async () => {
  const { m, send, setValues } = await model();
  await setValues({ selected: 2 });
  assert.equal(m.get("update").selected.points, 2);
  await send({ type: "press", target: "points", index: 1 });
  assert.equal(m.get("update").selected.points, 1);
  assert.equal(m.get("values").selected, 1);
});

test("a packed state: W unpacked before the model is ready", async () => {
  const state = figure();
  const raw = Buffer.from(state.weights, "base64");
  state.weights = deflateSync(raw).toString("base64");
  state._deflated = ["weights"];
  const { m, W, send } = await model(state);
  assert.deepEqual(W(), identity(3));
  await send({ type: "add", target: "points", xy: [3, 3] });
  await send({ type: "remove", target: "points", index: 3 });
  assert.deepEqual(W(), identity(3)); // the saved one again
});
