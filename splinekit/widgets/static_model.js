// A live figure without a kernel: anywidget's model interface served from a
// saved state (splinekit/widgets/saved.py), so that page.js runs unchanged
// on a static page (the course site, a figure saved as one HTML file).
//
// What the kernel would answer comes from the state's tables: a control
// moved to a stop gets that stop's patch (what the kernel sent there); a
// combination of controls the tables do not hold puts the other control
// back to its saved value and says so. A drag of the points is drawn by the
// page itself (W @ P); whatever else depends on the points (layers the
// kernel computes, readouts marked "points", controls that show a point's
// coordinates) is hidden or disabled, and the note says where it follows.
// A point added or removed goes where the kernel puts it (the same rule)
// and the page shows the kernel's patch for the new count (its W, its
// controls), where the tables hold it; elsewhere the note says that it
// works in Jupyter. Nothing shown is wrong for the points on screen.

/** @typedef {{label: string, href: string}} Link */

const MERGED = ["values", "update"];
/** the page's messages after which the kernel's message line shows the new state's */
const INPUTS = ["press", "move", "release", "control", "add", "remove"];

const WORDS_DE = {
  "This layer follows the points in Jupyter:": "Diese Ebene folgt den Punkten in Jupyter:",
  "Adding and removing points works in Jupyter:":
    "Punkte hinzufügen und entfernen geht in Jupyter:",
  "Turning the view works in Jupyter:": "Die Ansicht drehen geht in Jupyter:",
  "went back to": "ist zurück auf",
  "together with": "zusammen mit",
  "follows in Jupyter:": "folgt in Jupyter:",
  "moves in steps of": "bewegt sich hier in Schritten von",
  "here; every step in Jupyter:": "; jeden Schritt in Jupyter:",
  "The picture's text follows the points in Jupyter:":
    "Der Text im Bild folgt den Punkten in Jupyter:",
  "with points added or removed follows in Jupyter:":
    "folgt mit hinzugefügten oder entfernten Punkten in Jupyter:",
  "with points added or removed it follows in Jupyter:":
    "mit hinzugefügten oder entfernten Punkten folgt es in Jupyter:",
};

/** @param {string} text */
function base64Bytes(text) {
  const binary = atob(text || "");
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i++) bytes[i] = binary.charCodeAt(i);
  return bytes;
}

/** @param {string} text @returns {Promise<ArrayBuffer>} zlib data, inflated */
async function inflate(text) {
  const stream = new Blob([base64Bytes(text)]).stream()
    .pipeThrough(new DecompressionStream("deflate"));
  return new Response(stream).arrayBuffer();
}

/** @param {any} state @returns {Promise<any>} the tables of a packed state */
async function unpack(state) {
  const [json, buffer] = await Promise.all([inflate(state.tables_z),
                                            inflate(state.matrices_z || "")]);
  const tables = JSON.parse(new TextDecoder().decode(json));
  const all = new Float64Array(buffer, 0, Math.floor(buffer.byteLength / 8));
  tables.matrices = (tables.matrices || []).map(
    (/** @type {number[]} */ [offset, count]) => all.subarray(offset, offset + count));
  return tables;
}

/** @param {string} text */
function escapeHTML(text) {
  return String(text).replace(/[&<>"']/g, (c) => `&#${c.charCodeAt(0)};`);
}

/** @param {any} a @param {any} b */
function same(a, b) {
  return JSON.stringify(a) === JSON.stringify(b);
}

/**
 * Where a point added at `xy` goes, as the kernel puts it (CurveEditor's
 * nearest edge, the same arithmetic as saved.py's `_nearest_edge`): into
 * the nearest edge of the polygon `P`, before the first point or after the
 * last one when it lies beyond that end of its nearest edge.
 * @param {number[][]} P @param {number[]} xy @returns {number} its index
 */
export function insertion(P, xy) {
  let best = Infinity;
  let nearest = 0;
  let first = 0;
  let last = 0;
  for (let i = 0; i + 1 < P.length; i++) {
    const [ax, ay] = P[i];
    const ex = P[i + 1][0] - ax;
    const ey = P[i + 1][1] - ay;
    const length2 = ex * ex + ey * ey;
    const along = ((xy[0] - ax) * ex + (xy[1] - ay) * ey) / (length2 > 0 ? length2 : 1);
    const clipped = Math.min(1, Math.max(0, along));
    const dx = ax + clipped * ex - xy[0];
    const dy = ay + clipped * ey - xy[1];
    const distance = Math.sqrt(dx * dx + dy * dy);
    if (distance < best) { best = distance; nearest = i; }
    if (i === 0) first = along;
    last = along;
  }
  if (nearest === 0 && first < 0) return 0;
  if (nearest === P.length - 2 && last > 1) return P.length;
  return nearest + 1;
}

/**
 * The points a removal of point `index` takes, as the kernel removes them:
 * rule "one", that point; "joint", a joint (every third point) with its
 * two handles (the first or last joint with the two beside it); null for
 * a handle alone, which the kernel refuses.
 * @param {string} rule @param {number} count @param {number} index
 * @returns {number[] | null}
 */
export function removal(rule, count, index) {
  if (rule === "one") return [index];
  if (rule !== "joint" || index % 3) return null;
  if (index === 0) return [0, 1, 2];
  if (index === count - 1) return [count - 3, count - 2, count - 1];
  return [index - 1, index, index + 1];
}

/**
 * The model of one saved figure.
 * @param {any} state the saved state (`tables` or `tables_z`)
 * @param {{launch?: Link[] | string, language?: string,
 *          defer?: (f: () => void) => void}} [options]
 *   `launch`: where the figure runs with a kernel (links, or HTML with
 *   links only); `language`: "de" for German lines; `defer`: how the
 *   kernel's answers are delayed (default: a macrotask, as a socket's)
 */
export function createStaticModel(state, options = {}) {
  const defer = options.defer || ((f) => setTimeout(f, 0));
  const language = options.language
    || (typeof document !== "undefined" && document.documentElement.lang) || "en";
  const words = { ...(language.startsWith("de") ? WORDS_DE : {}), ...(state.words || {}) };
  /** @param {string} english */
  const say = (english) => words[english] || english;
  const launch = typeof options.launch === "string" ? options.launch
    : (options.launch || []).map((l) => `<a href="${escapeHTML(l.href)}">${escapeHTML(l.label)}</a>`)
      .join(" · ");

  const bytesKeys = new Set(state._bytes || []);
  /** bytes traits packed as zlib data (saved.py's pack_tables), unpacked in `ready` */
  const deflated = new Set(state._deflated || []);
  /** @type {Object<string, any>} the saved traits */
  const saved = {};
  for (const [name, value] of Object.entries(state)) {
    if (["_bytes", "_deflated", "tables", "tables_z", "matrices_z"].includes(name)) continue;
    saved[name] = bytesKeys.has(name) ? value : structuredClone(value);
  }
  /** @type {Object<string, Uint8Array>} the saved bytes traits */
  const savedBytes = {};
  for (const name of bytesKeys) {
    if (name in saved) savedBytes[name] = deflated.has(name) ? new Uint8Array(0) : base64Bytes(saved[name]);
  }
  /** @param {string} name @returns {DataView} a saved bytes trait as the page reads it */
  const savedView = (name) => new DataView((savedBytes[name] || new Uint8Array(0)).buffer);
  /** @type {Object<string, any>} what the page reads */
  const traits = {};
  for (const [name, value] of Object.entries(saved)) {
    traits[name] = bytesKeys.has(name) ? savedView(name) : value;
  }
  /** identity of what the bytes traits show (for the version counters) */
  const shownId = { image: "saved", weights: "saved" };
  let imageVersion = (saved.image_meta && saved.image_meta.version) || 0;
  let weightsVersion = (saved.weights_index && saved.weights_index.version) || 0;

  let tables = state.tables || null;
  const ready = Promise.all([
    tables || !state.tables_z ? null
      : unpack(state).then((t) => { tables = t; }).catch(() => { tables = null; }),
    ...[...deflated].filter((name) => name in saved).map((name) => inflate(saved[name])
      .then((buffer) => {
        savedBytes[name] = new Uint8Array(buffer);
        if (shownId[name] === "saved") {
          traits[name] = savedView(name);
          emit(`change:${name}`, model, traits[name]);
        }
      }).catch(() => {})),
  ]).then(() => {});

  /** @type {Map<string, Set<Function>>} */
  const listeners = new Map();
  /** @param {string} event @param {...any} args */
  function emit(event, ...args) {
    for (const handler of [...(listeners.get(event) || [])]) handler(...args);
  }

  // -- what the figure shows: the saved state, one entry's patch, the page's points
  /** @type {Object<string, any>} controls set away from their saved value */
  let assigned = {};
  /** @type {any} the applied entry's patch */
  let patch = {};
  /** @type {any} the pick of a point (press) on top */
  let pick = {};
  /** @type {Object<string, number[][]> | null} the page's points, once moved */
  let moved = null;
  /** @type {any} a refused add's or remove's patch (the kernel's message), until the next input */
  let refused = null;
  let seq = 0;
  /** how much of its natural width the page gives the figure (its `view`) */
  let fit = 1;
  let fitShown = 1;
  /** @type {Map<string, string>} lines of the note, by what caused them */
  const notes = new Map();
  const imageCache = new Map();
  const matrixCache = new Map();

  /** @param {number} id */
  function image(id) {
    if (!imageCache.has(id)) imageCache.set(id, new DataView(base64Bytes(tables.images[id]).buffer));
    return imageCache.get(id);
  }
  /** @param {number} id @returns {Float64Array} */
  function matrix(id) {
    if (!matrixCache.has(id)) {
      const m = tables.matrices[id];
      if (typeof m === "string") { // unpacked tables: base64 float64
        const bytes = base64Bytes(m);
        matrixCache.set(id, new Float64Array(bytes.buffer, 0, bytes.byteLength / 8));
      } else {
        matrixCache.set(id, m);
      }
    }
    return matrixCache.get(id);
  }
  /** @param {Object<string, number>} ids @param {any} index */
  function weights(ids, index) {
    let total = 0;
    for (const [, [offset, rows, cols]] of Object.entries(index.layers || {})) {
      total = Math.max(total, offset + rows * cols);
    }
    const out = new Float64Array(total);
    for (const [layer, [offset]] of Object.entries(index.layers || {})) {
      if (layer in ids) out.set(matrix(ids[layer]), offset);
    }
    return new DataView(out.buffer);
  }

  /** The traits the kernel would have sent for what is set now. */
  function compose() {
    /** @type {Object<string, any>} */
    const next = {};
    // another count of the points: the kernel's patch for it, under what is set
    const target = counted();
    const set = target ? countSet(target, assigned) : null;
    const layered = { ...(set ? set.patches[String(pointsOf(target).length)] : patch) };
    // the pick (selection) on top, where the entry says nothing of its keys
    for (const [name, value] of Object.entries(pick)) {
      if (!(name in layered)) layered[name] = value;
      else if (MERGED.includes(name) && !("full" in value) && !("full" in layered[name])) {
        layered[name] = { ...value, ...layered[name] };
      }
    }
    for (const [name, value] of Object.entries(saved)) {
      if (!(name in layered) || name === "weights" || name === "image") {
        next[name] = bytesKeys.has(name) ? null : structuredClone(value);
        continue;
      }
      const p = layered[name];
      if (MERGED.includes(name)) {
        next[name] = "full" in p ? structuredClone(p.full) : { ...structuredClone(value), ...p };
      } else if (bytesKeys.has(name)) {
        next[name] = p;
      } else {
        next[name] = structuredClone(p);
      }
    }
    const imageId = "image" in layered ? layered.image : "saved";
    const weightsId = "weights" in layered ? JSON.stringify(layered.weights) : "saved";
    if (next.update) next.update.seq = seq;
    // the page's own points, once moved: what depends on them waits for Jupyter
    const scene = next.scene || {};
    const follows = (tables && tables.follows) || { controls: [], background: false };
    if (moved && next.update) {
      next.update.points = { ...(next.update.points || {}), ...structuredClone(moved) };
      next.points = structuredClone(next.update.points);
      const visible = { ...(next.update.visible || {}) };
      for (const layer of scene.layers || []) {
        if (layer.source === "data" && layer.target !== null && layer.target in moved) {
          visible[layer.id] = false;
          if (next.update.data) delete next.update.data[layer.id];
        }
      }
      next.update.visible = visible;
      // sliders that show a coordinate of the selected point: of the page's points
      for (const [name, { target, axis }] of Object.entries((tables && tables.coordinates) || {})) {
        const index = (next.update.selected || {})[target];
        const P = next.update.points[target];
        if (P && index !== undefined && P[index]) {
          next.values = { ...next.values, [name]: P[index][axis] };
        }
      }
      const disabled = new Set(follows.controls || []);
      next.controls = (next.controls || []).map((spec) => {
        if (spec.kind === "readout" && spec.points) {
          next.values = { ...next.values, [spec.name]: "" };
          return spec;
        }
        return disabled.has(spec.name) ? { ...spec, disabled: true } : spec;
      });
    }
    for (const [name, value] of Object.entries(refused || {})) next[name] = structuredClone(value);
    return { next, imageId, weightsId, layered };
  }

  function noticeLine() {
    const lines = [...notes.values()];
    if (moved) {
      const scene = traits.scene || {};
      const hidden = (scene.layers || []).some((l) => l.source === "data" && l.target !== null
                                                && l.target in moved);
      const readouts = (traits.controls || []).some((s) => s.kind === "readout" && s.points);
      const follows = (tables && tables.follows) || {};
      if (hidden || readouts || (follows.controls || []).length) {
        lines.unshift(`${say("This layer follows the points in Jupyter:")} ${launch}`);
      }
      if (follows.background) {
        lines.push(`${say("The picture's text follows the points in Jupyter:")} ${launch}`);
      }
    }
    return [...new Set(lines)].join(" ");
  }

  /** Publish what differs from what the page has, as one kernel message. */
  function publish() {
    const { next, imageId, weightsId, layered } = compose();
    /** @type {string[]} */
    const changed = [];
    if (next.image_meta) next.image_meta.fit = fit; // the saved picture, drawn to the room
    if (imageId !== shownId.image || fit !== fitShown) {
      fitShown = fit;
      traits.image = imageId === "saved"
        ? savedView("image") : image(imageId);
      shownId.image = imageId;
      next.image_meta = { ...(next.image_meta || {}), version: ++imageVersion };
      changed.push("image");
    } else if (next.image_meta) {
      next.image_meta.version = traits.image_meta ? traits.image_meta.version : imageVersion;
    }
    if (weightsId !== shownId.weights) {
      traits.weights = weightsId === "saved"
        ? savedView("weights")
        : weights(layered.weights, next.weights_index);
      shownId.weights = weightsId;
      next.weights_index = { ...(next.weights_index || {}), version: ++weightsVersion };
      changed.push("weights");
    } else if (next.weights_index) {
      next.weights_index.version = traits.weights_index ? traits.weights_index.version
        : weightsVersion;
    }
    next.notice = noticeLine() || saved.notice || "";
    for (const [name, value] of Object.entries(next)) {
      if (bytesKeys.has(name)) continue;
      if (!same(value, traits[name])) {
        traits[name] = value;
        changed.push(name);
      }
    }
    // the page takes them as a kernel's: the scene before what draws on it
    const order = ["scene", "weights", "weights_index", "update", "image", "image_meta"];
    const rank = (/** @type {string} */ n) => (order.includes(n) ? order.indexOf(n) : order.length);
    changed.sort((a, b) => rank(a) - rank(b));
    for (const name of changed) emit(`change:${name}`, model, traits[name]);
  }

  // -- the tables -------------------------------------------------------------------
  /** @param {Object<string, any>} set */
  const keyOf = (set) => JSON.stringify(Object.keys(set).sort().map((k) => [k, set[k]]));
  /** @type {Map<string, any> | null} */
  let byKey = null;
  function index() {
    if (byKey || !tables) return byKey;
    byKey = new Map();
    for (const entry of tables.entries || []) byKey.set(keyOf(entry.set), entry);
    return byKey;
  }
  /** @param {string} name */
  function spec(name) {
    return (traits.controls || []).find((s) => s.name === name)
      || (saved.controls || []).find((/** @type {any} */ s) => s.name === name);
  }
  /** @param {string} name */
  const savedValue = (name) => (saved.values || {})[name];
  /** @param {string} name @param {any} value */
  function label(name, value) {
    const s = spec(name) || {};
    if ((s.kind === "menu" || s.kind === "toggle") && s.options) return s.options[value];
    return typeof value === "number" ? String(+value.toFixed(4)) : JSON.stringify(value);
  }
  /** @param {any} s */
  const numeric = (s) => s && (s.kind === "slider" || s.kind === "int-slider");

  /**
   * The entries that set exactly `others` and `name` (to any value), by
   * value; `name` at its saved value is the entry of `others` alone.
   * @param {string} name @param {Object<string, any>} others
   */
  function choices(name, others) {
    const found = [];
    const table = index();
    if (!table) return found;
    const wanted = Object.keys(others).length + 1;
    for (const entry of table.values()) {
      const keys = Object.keys(entry.set);
      if (keys.length !== wanted || !(name in entry.set)) continue;
      if (Object.entries(others).every(([k, v]) => same(entry.set[k], v))) {
        found.push({ value: entry.set[name], entry });
      }
    }
    if (!Object.keys(others).length) found.push({ value: savedValue(name), entry: null });
    else if (table.has(keyOf(others))) {
      found.push({ value: savedValue(name), entry: table.get(keyOf(others)) });
    }
    return found;
  }

  /** @param {string} name @param {any} value @param {any[]} found */
  function nearest(name, value, found) {
    if (!found.length) return null;
    if (!numeric(spec(name))) return found.find((c) => same(c.value, value)) || null;
    let best = found[0];
    for (const c of found) if (Math.abs(c.value - value) < Math.abs(best.value - value)) best = c;
    return best;
  }

  /** A control moved by the page to `value`. @param {string} name @param {any} value */
  function control(name, value) {
    const s = spec(name);
    if (!s || s.kind === "readout") return;
    const coordinate = tables && tables.coordinates && tables.coordinates[name];
    const target = counted();
    if (target && !coordinate) { countControl(target, name, value, s); return; }
    if (coordinate) { // moves the selected point, as a drag
      const { target, axis } = coordinate;
      const update = traits.update || {};
      const index = (update.selected || {})[target];
      const P = (moved && moved[target]) || (update.points || {})[target];
      if (P && index !== undefined && P[index] && Number.isFinite(+value)) {
        const xy = P[index].slice();
        xy[axis] = +value;
        movePoint(target, index, xy);
      }
      return;
    }
    notes.delete("control");
    const others = { ...assigned };
    delete others[name];
    let found = nearest(name, value, choices(name, others));
    let dropped = [];
    if (!found && Object.keys(others).length) {
      found = nearest(name, value, choices(name, {}));
      dropped = Object.keys(others);
    }
    if (!found) return; // nothing known: the page keeps showing the last state
    assigned = {};
    if (found.entry) {
      for (const [k, v] of Object.entries(found.entry.set)) {
        if (!same(v, savedValue(k))) assigned[k] = v;
      }
    }
    patch = found.entry ? found.entry.patch : {};
    // a control the pick (a press) also set: the pick gives way
    if (pick.values && Object.keys(pick.values).some((k) => k in assigned || k === name)) pick = {};
    for (const other of dropped) {
      const names = `<b>${escapeHTML((spec(other) || {}).label || other)}</b>`;
      notes.set("control", `${names} ${say("went back to")} ${escapeHTML(label(other, savedValue(other)))}: `
                 + `${say("together with")} <b>${escapeHTML(s.label || name)}</b> `
                 + `${say("follows in Jupyter:")} ${launch}`);
    }
    const step = tables && tables.steps && tables.steps[name];
    if (numeric(s) && Math.abs(found.value - value) > 1e-9 * Math.max(1, Math.abs(value))) {
      const by = step || "";
      notes.set("control", `${notes.has("control") ? notes.get("control") + " " : ""}`
                 + `<b>${escapeHTML(s.label || name)}</b> ${say("moves in steps of")} `
                 + `${escapeHTML(String(by ? +(+by).toFixed(6) : "…"))} `
                 + `${say("here; every step in Jupyter:")} ${launch}`);
    }
  }

  /** A point picked (a press): its selection; a control the press also sets gives way.
   * @param {string} target @param {number} index */
  function picked(target, index) {
    const P = pointsOf(target);
    if (!P || !Number.isInteger(index) || index < 0 || index >= P.length) return;
    select(target, index);
    const shown = Object.keys(pick.values || {}).filter((name) => name in assigned);
    if (shown.length) {
      for (const name of shown) delete assigned[name];
      patch = entryPatch(assigned);
    }
  }

  /** The selection of point `index` of `target`: the picks table's at the saved
   * count, at another the kernel's (the point selected, its index in the selector).
   * @param {string} target @param {number} index */
  function select(target, index) {
    if (pointsOf(target).length === savedCount(target)) {
      pick = ((tables && tables.picks && tables.picks[target]) || [])[index] || {};
      return;
    }
    const table = countTable(target) || {};
    const selected = { ...((saved.update || {}).selected || {}), [target]: index };
    pick = { update: { selected } };
    if (table.selector) pick.values = { [table.selector]: index };
  }

  // -- point counts: the kernel's patch for each count the tables hold ---------------------
  /** @param {string} target */
  function countTable(target) {
    return ((tables && tables.counts) || {})[target] || null;
  }
  /** @param {string} target @returns {number[][] | undefined} the points the page shows */
  function pointsOf(target) {
    return (moved && moved[target]) || ((saved.update || {}).points || {})[target];
  }
  /** @param {string} target */
  function savedCount(target) {
    return (((saved.update || {}).points || {})[target] || []).length;
  }
  /** @returns {string | null} the target whose points are not as many as saved */
  function counted() {
    for (const [target, points] of Object.entries(moved || {})) {
      if (points.length !== savedCount(target)) return target;
    }
    return null;
  }
  /** @param {string} target @param {Object<string, any>} settings the counts recorded under them */
  function countSet(target, settings) {
    const table = countTable(target);
    const key = keyOf(settings);
    return (table && (table.sets || []).find((/** @type {any} */ s) => keyOf(s.set) === key))
      || null;
  }
  /** @param {Object<string, any>} settings @returns {any} their entry's patch ({} saved) */
  function entryPatch(settings) {
    if (!Object.keys(settings).length) return {};
    const entry = (index() || new Map()).get(keyOf(settings));
    return entry ? entry.patch : {};
  }
  /** @param {string} target @param {any} set @param {number} count whether the page has it */
  function holds(target, set, count) {
    return count === savedCount(target) || String(count) in (set.patches || {});
  }

  /** The counts of `target` for what is set now; the controls set that they were not
   * recorded with (they go back to their saved values). @param {string} target */
  function countsNow(target) {
    const table = countTable(target);
    const other = counted();
    if (!table || (other && other !== target)) return null;
    const keys = new Set((table.sets || []).flatMap((/** @type {any} */ s) => Object.keys(s.set)));
    /** @type {Object<string, any>} */
    const wanted = {};
    const dropped = [];
    for (const [name, value] of Object.entries(assigned)) {
      if (name === table.selector) continue; // the selection moves to the new point
      if (keys.has(name)) wanted[name] = value; else dropped.push(name);
    }
    const set = countSet(target, wanted);
    return set ? { set, dropped } : null;
  }

  function inJupyter() {
    notes.set("points", `${say("Adding and removing points works in Jupyter:")} ${launch}`);
  }

  /** A point added at `xy` (a double-click) or after point `after` (the Insert key).
   * @param {string} target @param {any} xy @param {any} after */
  function addPoint(target, xy, after) {
    const P = pointsOf(target);
    if (!P || !P.length || !Array.isArray(xy) || xy.length < P[0].length
        || !xy.every((v) => Number.isFinite(v))) return;
    const found = countsNow(target);
    if (!found) { inJupyter(); return; }
    const { set } = found;
    const count = P.length;
    if (set.most && set.most.count === count) { refused = set.most.patch; return; }
    if (set.add !== "insert" || !holds(target, set, count + 1)) { inJupyter(); return; }
    let index;
    if (after === undefined || after === null) index = insertion(P, xy);
    else if (Number.isInteger(after) && after >= 0 && after < count) index = after + 1;
    else return;
    const points = P.map((p) => p.slice());
    points.splice(index, 0, xy.slice(0, P[0].length));
    changeCount(target, points, index, found);
  }

  /** Point `index` removed (a double-click on it, the Delete key), with what goes with it.
   * @param {string} target @param {any} index */
  function removePoint(target, index) {
    const P = pointsOf(target);
    if (!P || !Number.isInteger(index) || index < 0 || index >= P.length) return;
    const found = countsNow(target);
    if (!found) { inJupyter(); return; }
    const { set } = found;
    const count = P.length;
    if (set.fewest && set.fewest.count === count) { refused = set.fewest.patch; return; }
    const gone = set.remove ? removal(set.remove, count, index) : null;
    if (set.remove && gone === null && set.handle) { refused = set.handle.patch; return; }
    const points = P.filter((_, i) => !(gone || []).includes(i)).map((p) => p.slice());
    if (gone === null || !holds(target, set, points.length)) { inJupyter(); return; }
    changeCount(target, points, Math.min(gone[0], points.length - 1), found);
  }

  /** The page's points of `target` are `points` now, point `selected` selected.
   * @param {string} target @param {number[][]} points @param {number} selected
   * @param {{set: any, dropped: string[]}} found */
  function changeCount(target, points, selected, { set, dropped }) {
    notes.delete("points");
    notes.delete("control");
    if (dropped.length) {
      const names = dropped.map((name) => `<b>${escapeHTML((spec(name) || {}).label || name)}</b> `
        + `${say("went back to")} ${escapeHTML(label(name, savedValue(name)))}`).join(", ");
      notes.set("control", `${names}: ${say("with points added or removed it follows in Jupyter:")} `
                 + launch);
    }
    assigned = { ...set.set };
    patch = entryPatch(assigned);
    moved = { ...(moved || {}), [target]: points };
    select(target, selected);
  }

  /** A control moved while the points are not as many as saved: a menu's option the
   * counts were recorded under, the selector; the others follow in Jupyter.
   * @param {string} target @param {string} name @param {any} value @param {any} s its spec */
  function countControl(target, name, value, s) {
    notes.delete("control");
    const table = countTable(target) || {};
    const count = pointsOf(target).length;
    if (name === table.selector) {
      if (Number.isInteger(value) && value >= 0 && value < count) select(target, value);
      return;
    }
    const wanted = { ...assigned };
    if (same(value, savedValue(name))) delete wanted[name]; else wanted[name] = value;
    const set = countSet(target, wanted);
    if (set && String(count) in set.patches) {
      assigned = wanted;
      patch = entryPatch(wanted);
      return;
    }
    notes.set("control", `<b>${escapeHTML(s.label || name)}</b> `
               + `${say("with points added or removed follows in Jupyter:")} ${launch}`);
  }

  /** @param {string} target @param {number} index @param {any} xy */
  function movePoint(target, index, xy) {
    const update = traits.update || {};
    const points = (moved && moved[target]) || (update.points || {})[target];
    if (!points || !Array.isArray(xy) || !(index >= 0 && index < points.length)) return;
    if (!xy.every((v) => Number.isFinite(v))) return;
    const copy = points.map((p) => p.slice());
    copy[index] = xy.slice(0, copy[index].length);
    moved = { ...(moved || {}), [target]: copy };
  }

  /** @param {any} content */
  function handle(content) {
    if (!content || typeof content !== "object") return;
    if (Number.isSafeInteger(content.seq) && content.seq >= 0) seq = content.seq;
    if (INPUTS.includes(content.type)) refused = null; // the kernel's message line clears
    switch (content.type) {
      case "control": control(content.name, content.value); break;
      case "press": picked(content.target, content.index); break;
      case "move": case "release": movePoint(content.target, content.index, content.xy); break;
      case "add": addPoint(content.target, content.xy, content.after); break;
      case "remove": removePoint(content.target, content.index); break;
      case "mouse":
        if (content.event === "press") {
          notes.set("view", `${say("Turning the view works in Jupyter:")} ${launch}`);
        }
        break;
      case "view": {
        // the page has less room than the figure's natural width: the same
        // picture, shown smaller (a kernel would render it anew)
        const room = Number(content.fit);
        const next = Number.isFinite(room) && room > 0 && room <= 1 ? room : 1;
        if (next === fit) return;
        fit = next;
        break;
      }
      default: return; // image-ack: only answered
    }
    publish();
  }

  /** @type {Set<string>} traits the page set since its last save_changes */
  const pageSet = new Set();
  let before = { values: traits.values, points: traits.points };

  const model = {
    /** @param {string} name */
    get(name) { return traits[name]; },
    /** @param {string} name @param {any} value */
    set(name, value) {
      if (!pageSet.has(name)) before = { ...before, [name]: traits[name] };
      traits[name] = value;
      pageSet.add(name);
      emit(`change:${name}`, model, value);
    },
    save_changes() {
      const names = [...pageSet];
      pageSet.clear();
      const was = before;
      before = {};
      const given = { values: traits.values, points: traits.points };
      ready.then(() => defer(() => {
        let any = false;
        if (names.length) refused = null;
        if (names.includes("points")) {
          for (const [target, list] of Object.entries(given.points || {})) {
            if (!same(list, (was.points || {})[target])) {
              list.forEach((xy, i) => movePoint(target, i, xy));
              any = true;
            }
          }
        }
        if (names.includes("values")) {
          for (const [name, value] of Object.entries(given.values || {})) {
            if (!same(value, (was.values || {})[name])) { control(name, value); any = true; }
          }
        }
        if (any || names.length) publish();
      }));
    },
    /** @param {any} content */
    send(content) {
      ready.then(() => defer(() => {
        handle(content);
        if (content && Number.isSafeInteger(content.seq)) {
          emit("msg:custom", { type: "ack", seq: content.seq }, []);
        }
      }));
    },
    /** @param {string} event @param {Function} handler */
    on(event, handler) {
      if (!listeners.has(event)) listeners.set(event, new Set());
      /** @type {Set<Function>} */ (listeners.get(event)).add(handler);
    },
    /** @param {string} event @param {Function} handler */
    off(event, handler) {
      if (!event) { listeners.clear(); return; }
      const set = listeners.get(event);
      if (set) { if (handler) set.delete(handler); else set.clear(); }
    },
    /** for tests: the tables are read (a promise) */
    ready,
  };
  return model;
}

export default { createStaticModel };
