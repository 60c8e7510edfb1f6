// The page's model with sliders answered from the kernel's tables (page.js
// `createAnswering`), against a stand-in kernel: a static model of the same
// saved state that moves when told (tests/test_slider_tables.py writes the
// kernel's `tables` message and runs this with its path). Prints "ok".

import assert from "node:assert/strict";
import { readFileSync } from "node:fs";

const load = (path) => import(`data:text/javascript;base64,${
  readFileSync(new URL(path, import.meta.url)).toString("base64")}`);
const page = await load("../../splinekit/widgets/page.js");
const statics = await load("../../splinekit/widgets/static_model.js");
const message = JSON.parse(readFileSync(process.argv[2], "utf8"));
const name = Object.keys(message.stops)[0];
const stops = message.stops[name];
const tick = () => new Promise((resolve) => setTimeout(resolve, 5));

// the kernel: what it shows, what it was sent, its custom messages by hand
const inner = statics.createStaticModel(message.state, { defer: (f) => f() });
await inner.ready;
const toKernel = [];
const custom = new Set();
const kernel = {
  get: (n) => inner.get(n),
  set: (n, v) => inner.set(n, v),
  save_changes() { toKernel.push({ type: "save" }); },
  send: (m) => { toKernel.push(m); },
  on: (e, h) => { if (e === "msg:custom") custom.add(h); else inner.on(e, h); },
  off() {},
};
const model = page.createAnswering(kernel, { load: async () => statics, settleMs: 40 });
const seen = { update: 0, values: 0, acks: 0 };
model.on("change:update", () => { seen.update += 1; });
model.on("change:values", () => { seen.values += 1; });
model.on("msg:custom", (m) => { if (m && m.type === "ack") seen.acks += 1; });
for (const h of custom) h({ ...message });
for (let i = 0; i < 400 && !model.answering.sliders.length; i++) await tick();
assert.deepEqual(model.answering.sliders, [name]);

// moves to stops: answered by the tables, acknowledged, nothing to the kernel
const saved = model.get("values")[name];
const path = stops.filter((s) => s !== saved).slice(0, 12);
let seq = 10;
for (const value of path) model.send({ type: "control", name, value, seq: ++seq });
await tick();
assert.equal(model.answering.answered, path.length);
assert.equal(model.answering.showing, "tables");
assert.equal(seen.acks, path.length);
assert.equal(toKernel.filter((m) => m.type === "control").length, 0);
const last = path.at(-1);
assert.equal(model.get("values")[name], last);
assert.ok(model.get("update").seq >= seq); // the page's messages count as answered

// let go: the kernel gets the value; once it shows that state, it shows again, unchanged
model.set("values", { ...model.get("values"), [name]: last });
model.save_changes();
assert.equal(model.answering.showing, "tables"); // its own set is no answer of the kernel
const updates = seen.update;
inner.send({ type: "control", name, value: last }); // the kernel's state for it
await tick();
assert.equal(model.answering.showing, "kernel");
assert.equal(seen.update, updates); // the same on screen: no change

// the kernel shows something the tables do not: the kernel answers
inner.set("message", { text: "changed meanwhile", error: false });
model.send({ type: "control", name, value: path[0], seq: ++seq });
await tick();
assert.equal(model.answering.mismatches, 1);
assert.deepEqual(model.answering.differing, ["message"]);
assert.equal(toKernel.filter((m) => m.type === "control").length, 1);
assert.equal(model.answering.showing, "kernel");

// a value that is no stop goes to the kernel too
model.send({ type: "control", name, value: 0.12345, seq: ++seq });
await tick();
assert.equal(toKernel.filter((m) => m.type === "control").length, 2);
console.log("ok");
