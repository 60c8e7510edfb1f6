// static_model.js driven from Python: reads {"state", "steps"} (JSON) from
// stdin, gives the model each step as the page would (a message it sends,
// or {"values": {...}} set and saved) and writes, as one JSON list, what
// the model shows after each step: its traits, the bytes ones in base64.
// tests/test_saved_counts.py compares that with what the kernel shows
// after the same steps. Not a test file itself (node --test skips it).

import { readFileSync } from "node:fs";

const source = readFileSync(new URL("../../splinekit/widgets/static_model.js", import.meta.url));
const statics = await import(`data:text/javascript;base64,${source.toString("base64")}`);

const input = JSON.parse(readFileSync(0, "utf8"));
const model = statics.createStaticModel(input.state, {
  defer: (f) => f(), launch: [{ label: "Jupyter", href: "https://example.org/lab" }],
  language: input.language || "en",
});
await model.ready;

const bytes = new Set(["image", "weights"]);
const names = Object.keys(input.state).filter((n) => !["_bytes", "tables", "tables_z",
                                                        "matrices_z"].includes(n));

/** @param {DataView} view */
function base64(view) {
  return Buffer.from(view.buffer, view.byteOffset, view.byteLength).toString("base64");
}

function shown() {
  /** @type {Object<string, any>} */
  const out = {};
  for (const name of names) {
    const value = model.get(name);
    out[name] = bytes.has(name) && value ? base64(value) : value;
  }
  return out;
}

const out = [];
let seq = 0;
for (const step of input.steps) {
  if (step.values) {
    model.set("values", { ...model.get("values"), ...step.values });
    model.save_changes();
  } else {
    model.send({ ...step, seq: ++seq });
  }
  await new Promise((resolve) => setTimeout(resolve, 0)); // the answer
  out.push(shown());
}
process.stdout.write(JSON.stringify(out));
