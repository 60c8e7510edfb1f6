// @ts-check
// splinekit live figure, the page's side (an anywidget front-end module).
//
// Two canvases, one over the other:
//   base    the picture matplotlib rendered in the kernel (the background), at
//           the page's device pixel ratio;
//   overlay the moving artists ("layers"), drawn here in their matplotlib
//           styles; it takes the pointer and the keyboard.
// A layer's vertices are W @ P (W from the kernel, P the draggable points the
// page moves itself), P[selected], or data the kernel sent. Pointer moves
// redraw the overlay at once; messages to the kernel are paced (the kernel
// says how: its `pacing` trait): a few unanswered at most, consecutive moves
// merged (the newest wins), none at all while dragging when nothing the
// kernel computes moves. No build step, no dependencies.
//
// The parts, each a function or a factory with its own state, exported by
// name for the tests (tests/js); anywidget takes the default export:
//   geometry        data <-> device pixels, the clamp to the axes' limits,
//                   W @ P, the projection of 3-D vertices
//   createFigure    what the page shows: scene, points, selection, W, the
//                   kernel's vertices, the picture's geometry; picking
//   createOutbox    the messages to the kernel and their pacing
//   createPainter   the layers drawn on a 2-D context
//   createPointer   mouse, touch and pen, through a small input interface
//   createKeyboard  Tab, the arrows, Insert and Delete, through the same
//   createControls  the figure's own controls (sliders, menus, checkboxes, toggle
//                   buttons, readouts), from the kernel's specs and values
//   createLines     the message line and the note under the figure; the watch
//                   of the kernel's answers (waiting, gone)
//   createAnswering the kernel's model, with sliders answered in the page from
//                   the tables the kernel makes (splinekit/widgets/slider_tables.py)
//   render          anywidget's entry: the canvases, the model's traits, wiring

/**
 * @typedef {number[]} Point  [x, y] (or [x, y, z] for 3-D vertices)
 * @typedef {{transform: number[] | null, clip: number[], limits: number[] | null,
 *            projection?: number[], perspective?: boolean}} Axes
 *   one axes of the picture: data -> device px [a, b, c, d, e, f], clip box
 *   [x, y, w, h] in device px, limits [x0, x1, y0, y1]
 * @typedef {{version: number, width: number, height: number, scale: number,
 *            fit?: number, pixels_per_point: number, axes: Axes[]}} PictureMeta
 * @typedef {{id: string, axes: number, target: string | null, source: string,
 *            follow?: string, style: any}} Layer
 *   `follow: "hull"`: the page computes its vertices, the convex hull of the
 *   target's points
 * @typedef {{name: string, axes: number, local: boolean, addable: boolean}} Target
 * @typedef {{width?: number, height?: number, pick_radius?: number, layers?: Layer[],
 *            targets?: Target[], move_interval_ms?: number | null, key_step?: number[],
 *            forward_mouse?: boolean}} Scene
 * @typedef {{seq?: number, points?: Object<string, Point[]>,
 *            selected?: Object<string, number>, visible?: Object<string, boolean>,
 *            data?: Object<string, (number | null)[][]>}} Update
 * @typedef {{rows: number, cols: number, values: Float64Array}} Weights
 * @typedef {{in_flight: number, lost_after_ms: number}} Pacing
 * @typedef {{type: string, seq?: number, [key: string]: any}} Message
 * @typedef {{target: string, axes: number, index: number, distance: number}} Hit
 */

const DOUBLE_MS = 400; // two presses this close in time and place: a double-click
const DOUBLE_CSS_PX = 8;

// -- geometry ---------------------------------------------------------------------

/**
 * The device pixel of data point (x, y) in axes of affine map `transform`.
 * @param {number[]} transform  [a, b, c, d, e, f] as the canvas' setTransform
 * @param {number} x
 * @param {number} y
 * @returns {number[]}
 */
export function toPixel(transform, x, y) {
  const [a, b, c, d, e, f] = transform;
  return [a * x + c * y + e, b * x + d * y + f];
}

/**
 * Data vertices -> device pixels.
 * @param {number[]} transform
 * @param {Point[]} V
 * @returns {number[][]}
 */
export function toPixels(transform, V) {
  return V.map(([x, y]) => toPixel(transform, x, y));
}

/**
 * `xy` held inside `limits` [x0, x1, y0, y1] (either order); none: as it is.
 * @param {number[] | null | undefined} limits
 * @param {number[]} xy
 * @returns {number[]}
 */
export function clampToLimits(limits, xy) {
  if (!limits) return xy;
  const hold = (/** @type {number} */ v, /** @type {number} */ a, /** @type {number} */ b) =>
    Math.min(Math.max(v, Math.min(a, b)), Math.max(a, b));
  return [hold(xy[0], limits[0], limits[1]), hold(xy[1], limits[2], limits[3])];
}

/**
 * Device pixel (x, y) -> data coordinates of `axes` (held inside its limits
 * with `clamp`: a drag may leave the axes).
 * @param {Axes} axes
 * @param {number} x
 * @param {number} y
 * @param {boolean} clamp
 * @returns {number[]}
 */
export function toData(axes, x, y, clamp) {
  const [a, b, c, d, e, f] = /** @type {number[]} */ (axes.transform);
  const det = a * d - b * c;
  const xy = [(d * (x - e) - c * (y - f)) / det, (-b * (x - e) + a * (y - f)) / det];
  return clamp ? clampToLimits(axes.limits, xy) : xy;
}

/**
 * W @ P for 2-D points: the vertices of a layer the page computes.
 * @param {Weights} W
 * @param {Point[]} P
 * @returns {number[][]}
 */
export function weighted(W, P) {
  const V = new Array(W.rows);
  const w = W.values;
  for (let r = 0; r < W.rows; r++) {
    let x = 0;
    let y = 0;
    const row = r * W.cols;
    for (let j = 0; j < W.cols; j++) {
      x += w[row + j] * P[j][0];
      y += w[row + j] * P[j][1];
    }
    V[r] = [x, y];
  }
  return V;
}

/**
 * 3-D vertices projected with the matrix M (4x4, rows) of the picture shown,
 * as matplotlib projects a line: (x', y', z', w) = M (x, y, z, 1) -> (x'/w,
 * y'/w), left out (a break) when a perspective M puts it outside the view.
 * 2-D vertices, or axes without a projection: as they are.
 * @param {Point[] | null} V
 * @param {Axes | null | undefined} axes
 * @returns {Point[] | null}
 */
export function project(V, axes) {
  const M = axes && axes.projection;
  if (!M || !V || !axes) return V;
  return V.map((p) => {
    if (p.length < 3) return p;
    const [x, y, z] = p;
    if (![x, y, z].every(Number.isFinite)) return [NaN, NaN];
    const w = M[12] * x + M[13] * y + M[14] * z + M[15];
    const u = (M[0] * x + M[1] * y + M[2] * z + M[3]) / w;
    const v = (M[4] * x + M[5] * y + M[6] * z + M[7]) / w;
    const depth = (M[8] * x + M[9] * y + M[10] * z + M[11]) / w;
    if (axes.perspective && !(Math.abs(u) <= 1 && Math.abs(v) <= 1 && depth <= 0)) {
      return [NaN, NaN];
    }
    return [u, v];
  });
}

/**
 * Little-endian float64 numbers of a byte view (copied: a buffer from the
 * socket need not be 8-byte aligned).
 * @param {DataView | ArrayBufferView | null | undefined} view
 * @returns {Float64Array}
 */
export function floats(view) {
  if (!view || !view.byteLength) return new Float64Array(0);
  const bytes = new Uint8Array(view.buffer, view.byteOffset, view.byteLength);
  return new Float64Array(bytes.slice().buffer);
}

/**
 * The corners of the convex hull of 2-D points, counter-clockwise, as
 * splinekit.plot.convex_hull_vertices gives them: Andrew's monotone chain
 * over the points sorted by x (then y), duplicates dropped, every point
 * where a chain does not turn left (cross product <= 0) dropped; it starts
 * at the lowest-x point (lowest y among those). Fewer than three distinct
 * points: those, sorted; collinear points: the two ends.
 * @param {Point[]} P @returns {number[][]}
 */
export function convexHull(P) {
  const sorted = P.map((p) => [p[0], p[1]]).sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  const unique = sorted.filter((p, i) => i === 0 || p[0] !== sorted[i - 1][0] ||
                                         p[1] !== sorted[i - 1][1]);
  if (unique.length < 3) return unique;
  const lower = hullChain(unique);
  const upper = hullChain(unique.slice().reverse());
  return lower.slice(0, -1).concat(upper.slice(0, -1));
}

/** One chain of the monotone chain: the points kept where it turns left.
 * @param {number[][]} sequence @returns {number[][]} */
function hullChain(sequence) {
  /** @type {number[][]} */
  const hull = [];
  for (const p of sequence) {
    while (hull.length >= 2) {
      const a = hull[hull.length - 2];
      const b = hull[hull.length - 1];
      const cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]);
      if (cross > 0) break;
      hull.pop();
    }
    hull.push(p);
  }
  return hull;
}

// -- what the page shows ------------------------------------------------------------

/**
 * The figure as the page shows it: what the kernel sent (scene, W, update,
 * the picture's geometry) and the points the page moves itself. No DOM and
 * no model: whatever feeds it (the kernel's traits, a saved state) calls
 * the take* methods.
 */
export function createFigure() {
  /** @type {Scene} */
  let scene = {};
  /** @type {Layer[]} */
  let layers = [];
  /** @type {PictureMeta | null} */
  let meta = null;
  /** @type {Object<string, Point[]>} */
  const points = {};
  /** @type {Object<string, number>} */
  const selected = {};
  let kernelSelects = new Set(); // the targets whose selection the kernel keeps
  /** @type {Object<string, boolean>} */
  let visible = {};
  /** @type {Object<string, Point[]>} */
  let data = {};
  /** @type {Object<string, Weights>} */
  let weights = {};
  let updateSeq = 0;
  /** @type {string | null} */
  let focus = null; // the target the keyboard moves
  let gone = false; // no kernel any more: its data layers no longer follow

  /** @param {string | null} name @returns {Target | null} */
  function target(name) {
    return (scene.targets || []).find((t) => t.name === name) || null;
  }

  /** @param {Layer} layer @returns {Point[] | null} its vertices now (null: not yet) */
  function vertices(layer) {
    const P = layer.target === null ? undefined : points[layer.target];
    if (layer.source === "selected") {
      const i = layer.target === null ? undefined : selected[layer.target];
      return P && i !== undefined && i < P.length ? [P[i]] : [];
    }
    if (layer.source === "weights") {
      const W = weights[layer.id];
      return W && P && W.cols === P.length ? weighted(W, P) : null; // not in step: skip
    }
    if (layer.follow === "hull") return P ? convexHull(P) : [];
    return data[layer.id] || [];
  }

  /** @param {Layer} layer @returns {boolean} whether it is drawn (a kernel gone:
   * not the layers whose data would follow the points) */
  function showing(layer) {
    if (gone && layer.source === "data" && layer.target !== null) return false;
    return !!visible[layer.id];
  }

  return {
    get scene() { return scene; },
    get meta() { return meta; },
    get layers() { return layers; },
    get updateSeq() { return updateSeq; },
    get focus() { return focus; },
    set focus(name) { focus = name; },
    get gone() { return gone; },
    set gone(value) { gone = value; },
    points, selected, target, vertices,
    /** @param {Scene} next */
    takeScene(next) {
      scene = next || {};
      layers = (scene.layers || []).slice().sort((a, b) => a.style.zorder - b.style.zorder);
    },
    /** @param {{layers?: Object<string, number[]>}} index @param {Float64Array} values */
    takeWeights(index, values) {
      weights = {};
      for (const [id, [offset, rows, cols]] of Object.entries(index.layers || {})) {
        weights[id] = { rows, cols, values: values.subarray(offset, offset + rows * cols) };
      }
    },
    /**
     * The kernel's update; its points and selection replace the page's unless
     * the page is `ahead` of them (a drag, moves not yet answered).
     * @param {Update} update @param {(seq: number) => boolean} ahead
     */
    takeUpdate(update, ahead) {
      updateSeq = update.seq || 0;
      visible = update.visible || {};
      data = {}; // a break of a line (NaN) comes as null
      for (const [id, V] of Object.entries(update.data || {})) {
        data[id] = V.map((row) => row.map((c) => (c === null ? NaN : c)));
      }
      const current = !ahead(updateSeq);
      for (const [name, list] of Object.entries(update.points || {})) {
        if (current || !(name in points)) points[name] = list.map((p) => p.slice());
      }
      kernelSelects = new Set(Object.keys(update.selected || {}));
      for (const [name, index] of Object.entries(update.selected || {})) {
        if (current || !(name in selected)) selected[name] = index;
      }
    },
    /** @param {PictureMeta} next */
    takePicture(next) { meta = next; },
    /** @returns {{layer: Layer, axes: Axes, vertices: Point[]}[]} what to draw, in z order */
    drawn() {
      const shown = [];
      for (const layer of layers) {
        const axes = meta && meta.axes[layer.axes];
        if (!showing(layer) || !axes || !axes.transform) continue;
        const V = project(vertices(layer), axes);
        if (V && V.length) shown.push({ layer, axes, vertices: V });
      }
      return shown;
    },
    /** The selection the kernel keeps, as the page shows it. */
    kernelSelected() {
      return Object.fromEntries(Object.entries(selected).filter(([n]) => kernelSelects.has(n)));
    },
    /** @param {Layer} layer @returns {boolean} whether it is drawn */
    isVisible: showing,
  };
}

/** @typedef {ReturnType<typeof createFigure>} Figure */

/**
 * The draggable point nearest device pixel (x, y) within the pick radius
 * (points; doubled for a finger), or null.
 * @param {Figure} figure @param {number} x @param {number} y @param {boolean} touch
 * @returns {Hit | null}
 */
export function pick(figure, x, y, touch) {
  const meta = figure.meta;
  if (!meta) return null;
  const radius = (figure.scene.pick_radius || 10) * meta.pixels_per_point * (touch ? 2 : 1);
  /** @type {Hit | null} */
  let best = null;
  for (const target of figure.scene.targets || []) {
    const ax = meta.axes[target.axes];
    const P = figure.points[target.name];
    if (!ax || !ax.transform || !P || !inside(ax, x, y)) continue;
    for (let index = 0; index < P.length; index++) {
      const [px, py] = toPixel(ax.transform, P[index][0], P[index][1]);
      const distance = Math.hypot(px - x, py - y);
      if (distance <= radius && (!best || distance < best.distance)) {
        best = { target: target.name, axes: target.axes, index, distance };
      }
    }
  }
  return best;
}

/** @param {Axes} ax @param {number} x @param {number} y */
function inside(ax, x, y) {
  const [x0, y0, w, h] = ax.clip;
  return x0 <= x && x <= x0 + w && y0 <= y && y <= y0 + h;
}

/**
 * The target that takes a new point at device pixel (x, y): one that can
 * add points, in the axes there.
 * @param {Figure} figure @param {number} x @param {number} y @returns {Target | null}
 */
export function addTarget(figure, x, y) {
  const meta = figure.meta;
  if (!meta) return null;
  const axes = meta.axes.findIndex((ax) => inside(ax, x, y));
  return (figure.scene.targets || []).find((t) => t.addable && t.axes === axes) || null;
}

// -- messages to the kernel ------------------------------------------------------------

/**
 * `message` into the queue of messages not yet sent, merged with the one
 * waiting of its kind: a move replaces the move of the same point right
 * before it, a mouse move the mouse move right before it, a control's value
 * the same control's first unsent value (where that one was). Returns the
 * queue.
 * @param {Message[]} queue @param {Message} message @returns {Message[]}
 */
export function enqueue(queue, message) {
  const last = queue[queue.length - 1];
  const same = (/** @type {Message} */ m) => m.type === "control" && m.name === message.name;
  if (message.type === "move" && last && last.type === "move" &&
      last.target === message.target && last.index === message.index) {
    queue[queue.length - 1] = message;
  } else if (message.type === "mouse" && message.event === "move" && last &&
             last.type === "mouse" && last.event === "move") {
    queue[queue.length - 1] = message;
  } else if (message.type === "control" && queue.some(same)) {
    queue[queue.findIndex(same)] = message;
  } else {
    queue.push(message);
  }
  return queue;
}

/**
 * The page's messages to the kernel, paced: at most `pacing().in_flight`
 * unanswered (one unanswered for `lost_after_ms` counts as lost); a move
 * replaces the move of the same point still waiting (the newest wins), a
 * control's value the same control's; a move of a target the page draws
 * itself waits for `moveInterval(target)` ms since the last (null: not sent
 * at all, the release carries it). Told there is no kernel, it keeps the
 * newest of everything and sends nothing until there is one again.
 * `stats.sent` and `stats.acks` count what went and what was answered.
 * @param {{transport: (m: Message) => void, pacing: () => Pacing,
 *          moveInterval: (target: string) => number | null, now?: () => number,
 *          setTimer?: (f: () => void, ms: number) => any, clearTimer?: (t: any) => void,
 *          stats?: {sent: number, acks: number}}} options
 */
export function createOutbox({ transport, pacing, moveInterval, now = () => performance.now(),
                               setTimer = setTimeout, clearTimer = clearTimeout,
                               stats = { sent: 0, acks: 0 } }) {
  /** @type {Message[]} */
  const queue = [];
  let inFlight = 0;
  let sentAt = 0;
  let seq = 0;
  let lastMove = 0;
  let pointSeq = 0; // of the last message about points
  let timer = /** @type {any} */ (null);
  let kernel = true;

  /** @param {Message} message the newest of its kind replaces the one waiting */
  function send(message) {
    enqueue(queue, message);
    pump();
  }

  function pump() {
    if (!kernel) return;
    const time = now();
    const { in_flight: most, lost_after_ms: lost } = pacing();
    if (inFlight > 0 && time - sentAt > lost) inFlight = 0;
    while (kernel && queue.length && inFlight < most) {
      const message = queue[0];
      if (message.type === "move") {
        const interval = moveInterval(message.target);
        if (interval === null) { queue.shift(); continue; } // the release carries it
        const wait = lastMove + interval - time;
        if (wait > 0) {
          if (!timer) timer = setTimer(() => { timer = null; pump(); }, wait);
          return;
        }
        lastMove = time;
      }
      queue.shift();
      message.seq = ++seq;
      if (message.type !== "view") pointSeq = message.seq;
      transport(message);
      inFlight += 1;
      sentAt = time;
      stats.sent += 1;
    }
  }

  return {
    send, pump, stats,
    /** @param {Message} message sent at once, unnumbered (the view, a picture's ack) */
    sendNow(message) { if (kernel) transport(message); },
    /** The kernel answered one message. */
    acknowledged() { inFlight = Math.max(0, inFlight - 1); stats.acks += 1; pump(); },
    /** @param {boolean} available whether a kernel listens (none: hold everything) */
    setKernel(available) { kernel = available; if (available) { inFlight = 0; pump(); } },
    /** Whether a message about the points waits to be sent. */
    unsentPointChange() { return queue.some((m) => m.type !== "view" && m.type !== "image-ack"); },
    /** @param {number} updateSeq whether the page is ahead of the update answering it */
    ahead(updateSeq) { return this.unsentPointChange() || updateSeq < pointSeq; },
    get inFlight() { return inFlight; },
    get unsent() { return queue.length; },
    close() { if (timer) clearTimer(timer); timer = null; },
  };
}

// -- drawing ----------------------------------------------------------------------------

/** @param {number[] | null | undefined} c RGBA in 0..1 @returns {string | null} */
function rgba(c) {
  return c ? `rgba(${Math.round(c[0] * 255)},${Math.round(c[1] * 255)},` +
             `${Math.round(c[2] * 255)},${c[3]})` : null;
}

/**
 * A matplotlib path (codes 1 MOVETO, 2 LINETO, 3 CURVE3, 4 CURVE4, 79
 * CLOSEPOLY; vertices in points, y up) on a path of the canvas (y down),
 * `ppp` pixels per point.
 * @param {{path: number[][]}} marker @param {number} ppp @param {any} path a Path2D
 */
function markerPath(marker, ppp, path) {
  const v = marker.path;
  for (let i = 0; i < v.length; i++) {
    const [code, x, y] = v[i];
    if (code === 1) path.moveTo(x * ppp, -y * ppp);
    else if (code === 2) path.lineTo(x * ppp, -y * ppp);
    else if (code === 3 && i + 1 < v.length) {
      const [, x2, y2] = v[i + 1];
      path.quadraticCurveTo(x * ppp, -y * ppp, x2 * ppp, -y2 * ppp);
      i += 1;
    } else if (code === 4 && i + 2 < v.length) {
      const [, x2, y2] = v[i + 1];
      const [, x3, y3] = v[i + 2];
      path.bezierCurveTo(x * ppp, -y * ppp, x2 * ppp, -y2 * ppp, x3 * ppp, -y3 * ppp);
      i += 2;
    } else if (code === 79) path.closePath();
  }
  return path;
}

/**
 * @template T
 * @param {T[] | null | undefined} list @param {number} i
 * @returns {T | null} matplotlib repeats a collection's shorter property lists
 */
function perPoint(list, i) {
  return list && list.length ? list[i % list.length] : null;
}

/** @type {Object<string, CanvasTextAlign>} matplotlib's ha -> the canvas' */
const TEXT_ALIGN = { left: "left", center: "center", right: "right" };
/** @type {Object<string, CanvasTextBaseline>} matplotlib's va -> the canvas' */
const TEXT_BASELINE = { baseline: "alphabetic", center_baseline: "middle", center: "middle",
                        top: "top", bottom: "bottom" };

/**
 * Draws layers on a 2-D context in their matplotlib styles: lines, polygons,
 * markers, scatters, texts, clipped to their axes. It knows no model: it is
 * given the picture's geometry and each layer's vertices.
 * @param {CanvasRenderingContext2D} ctx
 * @param {() => any} makePath a new Path2D
 */
export function createPainter(ctx, makePath = () => new Path2D()) {
  const markers = new Map(); // layer id -> [ppp, Path2D]
  const units = new WeakMap(); // scatter style -> Path2D of its marker at 1 pt

  /** @param {{layer: Layer, axes: Axes, vertices: Point[]}[]} shown @param {number} ppp */
  function paint(shown, ppp) {
    ctx.setTransform(1, 0, 0, 1, 0, 0);
    ctx.clearRect(0, 0, ctx.canvas.width, ctx.canvas.height);
    for (const { layer, axes, vertices } of shown) {
      const px = toPixels(/** @type {number[]} */ (axes.transform), vertices);
      const style = layer.style;
      ctx.save();
      if (style.clip) {
        const [x0, y0, w, h] = axes.clip;
        ctx.beginPath();
        ctx.rect(x0, y0, w, h);
        ctx.clip();
      }
      if (style.type === "scatter") scatter(style, px, ppp);
      else if (style.type === "text") text(style, px, ppp);
      else line(layer, style, px, ppp);
      ctx.restore();
    }
  }

  /** @param {Layer} layer @param {any} style @param {number[][]} px @param {number} ppp */
  function line(layer, style, px, ppp) {
    ctx.lineWidth = style.width * ppp;
    ctx.lineCap = style.cap;
    ctx.lineJoin = style.join;
    ctx.setLineDash(style.dashes ? style.dashes.map((/** @type {number} */ v) => v * ppp) : []);
    ctx.lineDashOffset = (style.dash_offset || 0) * ppp;
    ctx.beginPath();
    let open = false;
    for (const [x, y] of px) {
      if (!Number.isFinite(x) || !Number.isFinite(y)) { open = false; continue; }
      if (open) ctx.lineTo(x, y); else { ctx.moveTo(x, y); open = true; }
    }
    if (style.type === "polygon") {
      ctx.closePath();
      if (style.face) { ctx.fillStyle = /** @type {string} */ (rgba(style.face)); ctx.fill(); }
    }
    if (style.color && style.width > 0) {
      ctx.strokeStyle = /** @type {string} */ (rgba(style.color));
      ctx.stroke();
    }
    if (style.marker) marks(layer, style.marker, px, ppp);
  }

  /** @param {Layer} layer @param {any} marker @param {number[][]} px @param {number} ppp */
  function marks(layer, marker, px, ppp) {
    let cached = markers.get(layer.id);
    if (!cached || cached[0] !== ppp) {
      cached = [ppp, markerPath(marker, ppp, makePath())];
      markers.set(layer.id, cached);
    }
    const path = cached[1];
    ctx.setLineDash([]);
    ctx.lineWidth = marker.edge_width * ppp;
    ctx.lineJoin = marker.join;
    ctx.lineCap = marker.cap;
    const face = rgba(marker.face);
    const edge = rgba(marker.edge);
    const clip = ctx.getTransform();
    for (const [x, y] of px) {
      if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
      ctx.setTransform(clip.a, clip.b, clip.c, clip.d, x, y);
      if (face) { ctx.fillStyle = face; ctx.fill(path); }
      if (edge && marker.edge_width > 0) { ctx.strokeStyle = edge; ctx.stroke(path); }
    }
    ctx.setTransform(clip);
  }

  /** One marker path scaled by sqrt(size) points per point, face then edge.
   * @param {any} style @param {number[][]} px @param {number} ppp */
  function scatter(style, px, ppp) {
    let unit = units.get(style);
    if (!unit) { unit = markerPath(style, 1, makePath()); units.set(style, unit); }
    const base = ctx.getTransform();
    ctx.setLineDash([]);
    ctx.lineJoin = style.join;
    ctx.lineCap = style.cap;
    for (let i = 0; i < px.length; i++) {
      const [x, y] = px[i];
      const k = Math.sqrt(perPoint(style.sizes, i) || 0) * ppp;
      if (!Number.isFinite(x) || !Number.isFinite(y) || !(k > 0)) continue;
      ctx.setTransform(k, 0, 0, k, x, y);
      const face = perPoint(style.faces, i);
      const edge = perPoint(style.edges, i);
      const width = perPoint(style.widths, i) || 0;
      if (face) { ctx.fillStyle = /** @type {string} */ (rgba(face)); ctx.fill(unit); }
      if (edge && width > 0) {
        ctx.lineWidth = width * ppp / k;
        ctx.strokeStyle = /** @type {string} */ (rgba(edge));
        ctx.stroke(unit);
      }
    }
    ctx.setTransform(base);
  }

  /** At each vertex (the anchor), shifted by the offset in points (y up).
   * @param {any} style @param {number[][]} px @param {number} ppp */
  function text(style, px, ppp) {
    if (!style.text || !style.color) return;
    const size = style.size * ppp;
    ctx.font = `${style.style} ${style.weight} ${size}px "${style.family}", sans-serif`;
    ctx.fillStyle = /** @type {string} */ (rgba(style.color));
    ctx.textAlign = TEXT_ALIGN[style.ha] || "left";
    ctx.textBaseline = TEXT_BASELINE[style.va] || "alphabetic";
    const lines = String(style.text).split("\n");
    const step = size * (style.linespacing || 1.2);
    const spread = (lines.length - 1) * step;
    const first = style.va === "top" ? 0 : style.va === "center" ||
                  style.va === "center_baseline" ? -spread / 2 : -spread;
    const [dx, dy] = style.offset || [0, 0];
    for (const [x, y] of px) {
      if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
      ctx.save();
      ctx.translate(x + dx * ppp, y - dy * ppp);
      if (style.rotation) ctx.rotate(-style.rotation * Math.PI / 180);
      lines.forEach((one, j) => ctx.fillText(one, 0, first + j * step));
      ctx.restore();
    }
  }

  return { paint, /** Marker paths are made again (a new scene or scale). */
           forget() { markers.clear(); } };
}

// -- input ---------------------------------------------------------------------------------

/**
 * What the pointer and the keyboard act on.
 * @typedef {{figure: Figure, send: (m: Message) => void, draw: () => void,
 *            surface: {point: (e: {clientX: number, clientY: number}) => number[],
 *                      focus: () => void, blur: () => void,
 *                      capture: (id: number) => void, release: (id: number) => void}}} Input
 *   `surface.point(event)`: device px and CSS px of the event on the overlay
 */

/**
 * Moves point `index` of a target the page draws itself and redraws (a
 * target the kernel moves waits for its update).
 * @param {Input} input @param {string} name @param {number} index @param {number[]} xy
 */
function moveLocal(input, name, index, xy) {
  const info = input.figure.target(name);
  const P = input.figure.points[name];
  if (info && info.local && P) {
    P[index] = xy;
    input.draw();
  }
}

/**
 * Mouse, touch and pen on the overlay: a press picks a point (or, on 3-D
 * axes, goes to matplotlib), a drag moves it, a double-click adds or
 * removes one.
 * @param {Input} input @param {() => number} now
 */
export function createPointer(input, now = () => performance.now()) {
  const { figure, send, surface } = input;
  /** @type {any} */
  let drag = null; // {target, index, axes, pointerId, moved} or {mouse, pointerId}
  /** @type {{time: number, x: number, y: number} | null} */
  let lastDown = null; // of the last press, in CSS px

  /** @param {number} x @param {number} y device px -> figure px at 100 dpi, y up */
  function figurePoint(x, y) {
    const meta = figure.meta;
    const s = meta ? meta.scale : 1;
    return [x / s, (meta ? meta.height / s : 0) - y / s];
  }

  /** @param {string} event @param {number} x @param {number} y */
  function mouse(event, x, y) {
    const [fx, fy] = figurePoint(x, y);
    send({ type: "mouse", event, x: fx, y: fy, button: 1 });
  }

  /** @param {PointerEvent} event */
  function down(event) {
    if (event.pointerType === "mouse" && event.button !== 0) return;
    if (!figure.meta) return;
    const [x, y, cx, cy] = surface.point(event);
    const time = now();
    const double = lastDown !== null && time - lastDown.time < DOUBLE_MS &&
                   Math.hypot(cx - lastDown.x, cy - lastDown.y) < DOUBLE_CSS_PX;
    lastDown = double ? null : { time, x: cx, y: cy };
    const hit = pick(figure, x, y, event.pointerType === "touch");
    event.preventDefault();
    surface.focus();
    if (double) {
      const target = hit ? null : addTarget(figure, x, y);
      if (hit) send({ type: "remove", target: hit.target, index: hit.index });
      else if (target) {
        const axes = /** @type {PictureMeta} */ (figure.meta).axes[target.axes];
        send({ type: "add", target: target.name, xy: toData(axes, x, y, true) });
      }
    } else if (hit) {
      drag = { target: hit.target, axes: hit.axes, index: hit.index,
               pointerId: event.pointerId, moved: false };
      figure.selected[hit.target] = hit.index;
      figure.focus = hit.target;
      surface.capture(event.pointerId);
      send({ type: "press", target: hit.target, index: hit.index });
      input.draw();
    } else if (figure.scene.forward_mouse) {
      drag = { mouse: true, pointerId: event.pointerId };
      surface.capture(event.pointerId);
      mouse("press", x, y);
    }
  }

  /** @param {PointerEvent} event */
  function move(event) {
    if (!drag || event.pointerId !== drag.pointerId) return;
    const [x, y] = surface.point(event);
    if (drag.mouse) { mouse("move", x, y); return; }
    const xy = toData(/** @type {PictureMeta} */ (figure.meta).axes[drag.axes], x, y, true);
    drag.moved = true;
    moveLocal(input, drag.target, drag.index, xy);
    send({ type: "move", target: drag.target, index: drag.index, xy });
  }

  /** @param {PointerEvent} event a release or a cancel */
  function up(event) {
    if (!drag || event.pointerId !== drag.pointerId) return;
    const [x, y] = surface.point(event);
    const finished = drag;
    drag = null;
    surface.release(event.pointerId);
    if (finished.mouse) { mouse("release", x, y); return; }
    let xy;
    if (event.type === "pointercancel" || !finished.moved) {
      xy = figure.points[finished.target][finished.index];
    } else {
      xy = toData(/** @type {PictureMeta} */ (figure.meta).axes[finished.axes], x, y, true);
      moveLocal(input, finished.target, finished.index, xy);
    }
    send({ type: "release", target: finished.target, index: finished.index, xy });
  }

  return { down, move, up, get dragging() { return drag !== null; } };
}

const ARROWS = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };

/**
 * The keyboard on the overlay: Tab selects the next point (Shift: the one
 * before), the arrows move it by the kernel's step (Shift: ten), Insert or
 * + adds a point after it, Delete or - removes it, Escape leaves.
 * @param {Input} input
 */
export function createKeyboard(input) {
  const { figure, send } = input;
  /** @type {{target: string, index: number, xy: number[]} | null} */
  let moving = null;

  function keyTarget() {
    const targets = figure.scene.targets || [];
    return figure.target(figure.focus) || targets[0] || null;
  }

  /** @param {KeyboardEvent} event */
  function key(event) {
    const target = keyTarget();
    if (!target || !figure.points[target.name]) return;
    if (event.key !== "Tab") event.stopPropagation();
    const name = target.name;
    const P = figure.points[name];
    const index = Math.min(figure.selected[name] || 0, P.length - 1);
    if (event.key === "Tab") {
      const next = index + (event.shiftKey ? -1 : 1);
      if (next < 0 || next >= P.length) return; // leave the figure
      event.preventDefault();
      figure.selected[name] = next;
      send({ type: "press", target: name, index: next });
      input.draw();
    } else if (event.key in ARROWS) {
      event.preventDefault();
      const [dx, dy] = ARROWS[/** @type {keyof ARROWS} */ (event.key)];
      const step = (figure.scene.key_step || [0.1, 0.1]).map((v) => v * (event.shiftKey ? 10 : 1));
      const axes = figure.meta && figure.meta.axes[target.axes];
      const xy = clampToLimits(axes && axes.limits,
                               [P[index][0] + dx * step[0], P[index][1] + dy * step[1]]);
      moving = { target: name, index, xy };
      if (target.local) moveLocal(input, name, index, xy); else P[index] = xy;
      send({ type: "move", target: name, index, xy });
    } else if (event.key === "Delete" || event.key === "Backspace" || event.key === "-") {
      event.preventDefault();
      send({ type: "remove", target: name, index });
    } else if (event.key === "Insert" || event.key === "+" || event.key === "=") {
      event.preventDefault();
      send({ type: "add", target: name, xy: between(P, index), after: index });
    } else if (event.key === "Escape") {
      input.surface.blur();
    }
  }

  /** @param {KeyboardEvent} event the arrow's release lets the point go */
  function keyUp(event) {
    if (moving && event.key.startsWith("Arrow")) {
      const { target, index, xy } = moving;
      moving = null;
      send({ type: "release", target, index, xy });
    }
  }

  function focus() {
    const target = keyTarget();
    if (target && figure.selected[target.name] === undefined) figure.selected[target.name] = 0;
    if (target) figure.focus = target.name;
    input.draw();
  }

  return { key, keyUp, focus };
}

/**
 * Where a point added after point `index` goes: halfway to the next, or
 * beyond the last as far again as half its last edge.
 * @param {Point[]} P @param {number} index @returns {number[]}
 */
function between(P, index) {
  const a = P[index];
  const b = index + 1 < P.length ? P[index + 1] : null;
  const before = index > 0 ? P[index - 1] : null;
  if (b) return [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2];
  if (before) return [a[0] + (a[0] - before[0]) / 2, a[1] + (a[1] - before[1]) / 2];
  return a.slice();
}

// -- the figure's controls -------------------------------------------------------------------

/**
 * @typedef {{name: string, kind: string, label?: string, min?: number, max?: number,
 *            step?: number, format?: string, options?: string[], disabled?: boolean,
 *            group?: number, points?: boolean, height?: number}} ControlSpec
 *   one control of the `controls` trait (its value is in the `values` trait)
 */

/**
 * `x` with `digits` digits after the point, as Python's format(x, ".Nf")
 * writes it: a tie (an exact half in binary) rounds to even, a negative
 * number that rounds to zero keeps its sign.
 * @param {number} x @param {number} digits @returns {string}
 */
export function fixed(x, digits) {
  if (Number.isNaN(x)) return "nan";
  if (!Number.isFinite(x)) return x > 0 ? "inf" : "-inf";
  const sign = x < 0 || Object.is(x, -0) ? "-" : "";
  const size = Math.abs(x);
  if (size >= 1e21) return sign + size.toFixed(digits); // no such slider value
  let text = size.toFixed(digits);
  const exact = size.toFixed(100); // every digit of the double
  const cut = exact.indexOf(".") + 1 + digits;
  if (/^50*$/.test(exact.slice(cut))) { // a tie: toFixed took the larger, Python the even
    const last = Number((digits ? exact.slice(0, cut) : exact.slice(0, cut - 1)).slice(-1));
    if (last % 2 === 0) text = digits ? exact.slice(0, cut) : exact.slice(0, cut - 1);
  }
  return sign + text;
}

/**
 * A slider's value as its readout shows it: `format` of Python's format
 * mini-language, ".Nf" or "d" (none: "d" for whole numbers of an int
 * slider, else as many digits as the step has).
 * @param {string | undefined} format @param {number} value @param {number} [step]
 * @returns {string}
 */
export function formatValue(format, value, step) {
  const places = format && /^\.(\d+)f$/.exec(format);
  if (places) return fixed(Number(value), Number(places[1]));
  if (format === "d") return fixed(Math.round(Number(value)), 0);
  return fixed(Number(value), stepDigits(step));
}

/** @param {number | undefined} step @returns {number} the digits after the point it has */
export function stepDigits(step) {
  if (!step || !Number.isFinite(step)) return 2;
  const text = String(step);
  const exponent = /e-(\d+)$/.exec(text);
  if (exponent) {
    const mantissa = text.split("e")[0].split(".")[1] || "";
    return Math.min(20, Number(exponent[1]) + mantissa.length);
  }
  return (text.split(".")[1] || "").length;
}

/**
 * The value of a control's input, in the JSON form of the `values` trait:
 * the text of a range input -> a number (int slider: a whole one), a
 * select's selected indices -> an index (menu) or a list (multi).
 * @param {ControlSpec} spec @param {string | number[] | boolean} raw
 * @returns {number | number[] | boolean | string}
 */
export function readValue(spec, raw) {
  switch (spec.kind) {
    case "slider": return Number(raw);
    case "int-slider": return Math.round(Number(raw));
    case "menu": return Array.isArray(raw) ? (raw.length ? raw[0] : -1) : Number(raw);
    case "multi": return Array.isArray(raw) ? raw.slice() : [Number(raw)];
    case "checkbox": return !!raw;
    case "toggle": return Number(raw);
    default: return String(raw);
  }
}

/**
 * The controls in their columns: one list per group, the groups in the
 * order of their numbers, each keeping the specs' order.
 * @param {ControlSpec[]} specs @returns {ControlSpec[][]}
 */
export function groupControls(specs) {
  /** @type {Map<number, ControlSpec[]>} */
  const groups = new Map();
  for (const spec of specs) {
    const group = Number.isFinite(spec.group) ? Number(spec.group) : 0;
    if (!groups.has(group)) groups.set(group, []);
    /** @type {ControlSpec[]} */ (groups.get(group)).push(spec);
  }
  return [...groups.keys()].sort((a, b) => a - b).map((g) => /** @type {ControlSpec[]} */ (groups.get(g)));
}

/** @param {any} specs the `controls` trait @returns {ControlSpec[]} its specs (anything else: none) */
export function controlSpecs(specs) {
  return Array.isArray(specs) ? specs.filter((s) => s && typeof s.name === "string") : [];
}

/**
 * The toggle button an arrow key goes to from button `index` of `count`
 * (left and up: the one before, right and down: the next, round the ends;
 * Home, End: the first, the last); another key: null.
 * @param {string} key @param {number} index @param {number} count @returns {number | null}
 */
export function toggleStep(key, index, count) {
  if (!count) return null;
  if (key === "ArrowLeft" || key === "ArrowUp") return (index - 1 + count) % count;
  if (key === "ArrowRight" || key === "ArrowDown") return (index + 1) % count;
  if (key === "Home") return 0;
  if (key === "End") return count - 1;
  return null;
}

/**
 * The points of a target after a point of it was let go at `xy`: a copy.
 * @param {Point[]} P @param {number} index @param {number[]} xy @returns {Point[]}
 */
export function releasedPoints(P, index, xy) {
  const copy = P.map((p) => p.slice());
  if (index >= 0 && index < copy.length) copy[index] = xy.slice();
  return copy;
}

/**
 * One control in the page.
 * @typedef {{spec: ControlSpec, key: string, el: HTMLElement, value: any,
 *            held: boolean, show: (value: any) => void, focusable: () => HTMLElement[]}} Control
 * What a control tells: `moved` (send the value to the kernel now), `set`
 * (it was let go: the `values` trait takes it).
 * @typedef {{moved: (name: string, value: any) => void,
 *            set: (name: string, value: any) => void,
 *            near?: (name: string) => void}} ControlHooks
 */

let controlIds = 0;

/** @param {ControlSpec} spec @returns {string} what makes the control (not where it goes) */
function controlKey(spec) {
  const { group, ...made } = spec;
  return JSON.stringify(made);
}

/** Elements that take keys: the figure's, not the notebook's (JupyterLab's
 * command mode takes the arrow keys of a focused range input otherwise). */
const KEYED = new Set(["input", "select", "button"]);

/** @param {Document} doc @param {string} tag @param {string} [className] @param {string} [text] */
function element(doc, tag, className, text) {
  const node = doc.createElement(tag);
  if (className) node.className = className;
  if (text !== undefined) node.textContent = text;
  if (KEYED.has(tag)) {
    node.setAttribute("data-lm-suppress-shortcuts", "true"); // JupyterLab
    node.setAttribute("data-p-suppress-shortcuts", "true"); // Notebook 7
  }
  return node;
}

/** @param {Document} doc @param {ControlSpec} spec @returns {HTMLElement} */
function controlBox(doc, spec) {
  const box = element(doc, "div", "splinekit-control");
  box.dataset.name = spec.name;
  box.dataset.kind = spec.kind;
  if (spec.disabled) box.classList.add("disabled");
  return box;
}

/** @param {Document} doc @param {ControlSpec} spec @param {string} [forId] */
function controlLabel(doc, spec, forId) {
  const label = /** @type {HTMLLabelElement} */ (element(doc, "label", "splinekit-label",
                                                         spec.label || ""));
  if (forId) label.htmlFor = forId;
  return label;
}

/**
 * A slider (float or int): label, range input on its step grid, readout.
 * While the pointer holds it, the kernel's values wait.
 * @param {Document} doc @param {ControlSpec} spec @param {ControlHooks} hooks @returns {Control}
 */
function makeSlider(doc, spec, hooks) {
  const box = controlBox(doc, spec);
  const input = /** @type {HTMLInputElement} */ (element(doc, "input"));
  input.type = "range";
  input.id = `splinekit-control-${++controlIds}`;
  const step = spec.step || (spec.kind === "int-slider" ? 1 : 0.01);
  input.min = String(spec.min ?? 0);
  input.max = String(spec.max ?? 1);
  input.step = String(step);
  input.disabled = !!spec.disabled;
  const readout = element(doc, "span", "splinekit-readout");
  box.append(controlLabel(doc, spec, input.id), input, readout);
  const control = /** @type {Control} */ ({
    spec, key: controlKey(spec), el: box, value: null, held: false,
    /** @param {any} value */
    show(value) { // what did not change is not written (each write costs the page a layout)
      control.value = value;
      const text = String(value);
      if (input.value !== text) input.value = text;
      const shown = formatValue(spec.format, value, step);
      if (readout.textContent !== shown) readout.textContent = shown;
    },
    focusable: () => [input],
  });
  let pressed = /** @type {any} */ (null); // the value when the pointer took it
  let waiting = /** @type {any} */ (undefined); // a kernel value that came meanwhile
  const take = () => {
    const value = readValue(spec, input.value);
    control.value = value;
    const shown = formatValue(spec.format, value, step);
    if (readout.textContent !== shown) readout.textContent = shown;
    return value;
  };
  input.addEventListener("input", () => hooks.moved(spec.name, take()));
  // the pointer or the keyboard on its way to the slider: the kernel may make its table
  const near = () => { if (hooks.near) hooks.near(spec.name); };
  input.addEventListener("pointerenter", near);
  input.addEventListener("focus", near);
  input.addEventListener("change", () => { letGo(false); hooks.set(spec.name, take()); });
  /** @param {boolean} still whether nothing changed: then the kernel's value shows */
  function letGo(still) {
    if (!control.held) return;
    control.held = false;
    const kernel = waiting;
    waiting = undefined;
    if (still && kernel !== undefined && readValue(spec, input.value) === pressed) control.show(kernel);
  }
  input.addEventListener("pointerdown", () => {
    control.held = true;
    pressed = readValue(spec, input.value);
    const up = () => { doc.removeEventListener("pointerup", up, true);
                       doc.removeEventListener("pointercancel", up, true); letGo(true); };
    doc.addEventListener("pointerup", up, true);
    doc.addEventListener("pointercancel", up, true);
  });
  const show = control.show;
  control.show = (value) => { if (control.held) waiting = value; else show(value); };
  return control;
}

/**
 * A menu (one option) or a multi (several): label and select.
 * @param {Document} doc @param {ControlSpec} spec @param {ControlHooks} hooks @returns {Control}
 */
function makeSelect(doc, spec, hooks) {
  const box = controlBox(doc, spec);
  const select = /** @type {HTMLSelectElement} */ (element(doc, "select"));
  select.id = `splinekit-control-${++controlIds}`;
  select.multiple = spec.kind === "multi";
  select.disabled = !!spec.disabled;
  (spec.options || []).forEach((text, index) => {
    const option = /** @type {HTMLOptionElement} */ (element(doc, "option", undefined, String(text)));
    option.value = String(index);
    select.append(option);
  });
  if (select.multiple) select.size = Math.min(Math.max((spec.options || []).length, 2), 6);
  box.append(controlLabel(doc, spec, select.id), select);
  const selected = () => [...select.options].filter((o) => o.selected).map((o) => Number(o.value));
  const control = /** @type {Control} */ ({
    spec, key: controlKey(spec), el: box, value: null, held: false,
    /** @param {any} value */
    show(value) {
      control.value = value;
      const chosen = new Set(Array.isArray(value) ? value : [value]);
      [...select.options].forEach((o, i) => { if (o.selected !== chosen.has(i)) o.selected = chosen.has(i); });
    },
    focusable: () => [select],
  });
  select.addEventListener("change", () => {
    const value = readValue(spec, selected());
    control.value = value;
    hooks.moved(spec.name, value);
    hooks.set(spec.name, value);
  });
  return control;
}

/**
 * A checkbox: its label holds the box and the text.
 * @param {Document} doc @param {ControlSpec} spec @param {ControlHooks} hooks @returns {Control}
 */
function makeCheckbox(doc, spec, hooks) {
  const box = controlBox(doc, spec);
  const label = element(doc, "label", "splinekit-label");
  const input = /** @type {HTMLInputElement} */ (element(doc, "input"));
  input.type = "checkbox";
  input.disabled = !!spec.disabled;
  label.append(input, element(doc, "span", "splinekit-check-text", spec.label || ""));
  box.append(label);
  const control = /** @type {Control} */ ({
    spec, key: controlKey(spec), el: box, value: null, held: false,
    /** @param {any} value */
    show(value) { control.value = !!value; if (input.checked !== !!value) input.checked = !!value; },
    focusable: () => [input],
  });
  input.addEventListener("change", () => {
    control.value = input.checked;
    hooks.moved(spec.name, input.checked);
    hooks.set(spec.name, input.checked);
  });
  return control;
}

/**
 * Toggle buttons: one pressed (aria-pressed), the arrow keys move between
 * them and press the one they reach.
 * @param {Document} doc @param {ControlSpec} spec @param {ControlHooks} hooks @returns {Control}
 */
function makeToggle(doc, spec, hooks) {
  const box = controlBox(doc, spec);
  const row = element(doc, "div", "splinekit-toggle");
  row.setAttribute("role", "group");
  if (spec.label) row.setAttribute("aria-label", spec.label);
  const buttons = (spec.options || []).map((text) => {
    const button = /** @type {HTMLButtonElement} */ (element(doc, "button", "splinekit-toggle-button",
                                                             String(text)));
    button.type = "button";
    button.disabled = !!spec.disabled;
    button.setAttribute("aria-pressed", "false");
    return button;
  });
  row.append(...buttons);
  box.append(controlLabel(doc, spec), row);
  const control = /** @type {Control} */ ({
    spec, key: controlKey(spec), el: box, value: null, held: false,
    /** @param {any} value */
    show(value) {
      control.value = value;
      buttons.forEach((b, i) => {
        if (b.getAttribute("aria-pressed") !== String(i === value)) b.setAttribute("aria-pressed", String(i === value));
      });
    },
    focusable: () => buttons,
  });
  /** @param {number} index */
  const press = (index) => {
    if (index === control.value) return;
    control.show(index);
    hooks.moved(spec.name, index);
    hooks.set(spec.name, index);
  };
  buttons.forEach((button, index) => {
    button.addEventListener("click", () => press(index));
    button.addEventListener("keydown", (event) => {
      const next = toggleStep(event.key, index, buttons.length);
      if (next === null) return;
      event.preventDefault();
      buttons[next].focus();
      press(next);
    });
  });
  return control;
}

/**
 * A readout: HTML the kernel writes (trusted: the kernel is the figure's
 * author), under its label when it has one.
 * @param {Document} doc @param {ControlSpec} spec @returns {Control}
 */
function makeReadout(doc, spec) {
  const box = controlBox(doc, spec);
  const html = element(doc, "div", "splinekit-readout-html");
  if (spec.height) { // a box of its own height: what changes inside moves nothing outside
    html.style.height = `${spec.height}px`;
    html.style.overflow = "auto";
    html.style.contain = "layout paint";
  }
  if (spec.label) box.append(controlLabel(doc, spec));
  box.append(html);
  // new text more often than every READOUT_MS (a slider swept): the newest
  // then, so that parsing and laying out HTML does not slow the figure down
  let written = /** @type {string | null} */ (null);
  let later = /** @type {any} */ (null);
  const write = () => {
    later = null;
    if (control.value !== written) {
      written = control.value;
      html.innerHTML = written;
      later = setTimeout(write, READOUT_MS);
    }
  };
  const control = /** @type {Control} */ ({
    spec, key: controlKey(spec), el: box, value: "", held: false,
    /** @param {any} value */
    show(value) {
      control.value = value === null || value === undefined ? "" : String(value);
      if (!later) write();
    },
    focusable: () => [],
  });
  return control;
}

/** Milliseconds a readout's HTML stays at least before the next (see makeReadout). */
const READOUT_MS = 100;

/** @type {Object<string, (doc: Document, spec: ControlSpec, hooks: ControlHooks) => Control>} */
const CONTROL_MAKERS = {
  slider: makeSlider, "int-slider": makeSlider, menu: makeSelect, multi: makeSelect,
  checkbox: makeCheckbox, toggle: makeToggle, readout: makeReadout,
};

/**
 * The figure's own controls, drawn from the `controls` trait (the specs, in
 * display order) and showing the `values` trait: sliders, menus, multi
 * selects, checkboxes, toggle buttons and readouts, in columns (one per
 * group) that wrap. A control whose spec did not change is kept as it is
 * (a slider being held goes on being held); the focus stays on the control
 * that had it. Values shown from the kernel never go back to it; a slider
 * the pointer holds takes them when it is let go (if it did not move).
 * @param {Document} doc @param {ControlHooks} hooks
 */
export function createControls(doc, hooks) {
  const root = element(doc, "div", "splinekit-controls");
  /** @type {Map<string, Control>} */
  let controls = new Map();
  let layout = "";

  /** @param {ControlSpec[]} specs @param {Object<string, any>} values */
  function build(specs, values) {
    const next = specs.map((s) => JSON.stringify(s)).join("\n");
    if (next === layout) { show(values); return; }
    layout = next;
    const focus = focused();
    /** @type {Map<string, Control>} */
    const kept = new Map();
    // elements that stay where they are are not moved: a slider taken out of
    // the page, even for a moment, lets go of the pointer that drags it
    const columns = groupControls(specs).map((group, number) => {
      const old = /** @type {HTMLElement | undefined} */ (root.children[number]);
      const column = old || element(doc, "div", "splinekit-group");
      const made = group.map((spec) => {
        const before = controls.get(spec.name);
        const control = before && before.key === controlKey(spec) ? before
          : (CONTROL_MAKERS[spec.kind] || makeReadout)(doc, spec, hooks);
        kept.set(spec.name, control);
        return control.el;
      });
      for (const child of [...column.children]) if (!made.includes(child)) child.remove();
      made.forEach((el, index) => {
        if (column.children[index] !== el) column.insertBefore(el, column.children[index] || null);
      });
      return column;
    });
    controls = kept;
    columns.forEach((column, number) => {
      if (root.children[number] !== column) root.insertBefore(column, root.children[number] || null);
    });
    while (root.children.length > columns.length) /** @type {Element} */ (root.lastChild).remove();
    root.hidden = specs.length === 0;
    show(values);
    if (focus) refocus(focus);
  }

  /** @returns {{name: string, index: number} | null} the control that has the focus */
  function focused() {
    const active = doc.activeElement;
    if (!active || !root.contains(active)) return null;
    for (const [name, control] of controls) {
      const index = control.focusable().indexOf(/** @type {HTMLElement} */ (active));
      if (index >= 0) return { name, index };
    }
    return null;
  }

  /** @param {{name: string, index: number}} focus */
  function refocus({ name, index }) {
    const control = controls.get(name);
    const targets = control ? control.focusable() : [];
    const target = targets[Math.min(index, targets.length - 1)];
    if (target && doc.activeElement !== target) target.focus({ preventScroll: true });
  }

  /** @param {Object<string, any>} values the kernel's (a control held keeps its own) */
  function show(values) {
    for (const [name, control] of controls) {
      if (name in values) control.show(values[name]);
    }
  }

  return {
    root, build, show,
    /** @returns {Object<string, any>} every control's value, as shown */
    values() { return Object.fromEntries([...controls].map(([n, c]) => [n, c.value])); },
  };
}

// -- the lines under the figure -------------------------------------------------------------

/** A message unanswered this many times `lost_after_ms`: the kernel counts as gone. */
const GONE_AFTER_LOST = 3;

/** The page's own lines, in English (the `words` trait translates them). */
export const LINES = {
  waiting: "Waiting for the kernel: the figure goes on drawing, and your last move goes " +
           "to the kernel when it answers.",
  gone: "This figure's kernel is gone: run the cell again to make it live.",
};

/**
 * What the page says of its kernel: a message unanswered since `since` (null:
 * none) for `lost` ms -> "waiting", for GONE_AFTER_LOST times that -> "gone".
 * @param {number | null} since @param {number} time @param {number} lost
 * @returns {"waiting" | "gone" | null}
 */
export function kernelLine(since, time, lost) {
  if (since === null) return null;
  const waited = time - since;
  if (waited >= GONE_AFTER_LOST * lost) return "gone";
  return waited >= lost ? "waiting" : null;
}

/**
 * Watches the kernel's answers: `sent()` when a message went (the first
 * unanswered one starts the clock), `answered()` when an ack came (the
 * clock stops, the line goes), `failed()` when sending threw (gone at
 * once). `changed(line)` is told each change of the line; "gone" stays
 * until an answer comes.
 * @param {{lostAfter: () => number, changed: (line: "waiting" | "gone" | null) => void,
 *          now?: () => number, setTimer?: (f: () => void, ms: number) => any,
 *          clearTimer?: (t: any) => void}} options
 */
export function createKernelWatch({ lostAfter, changed, now = () => performance.now(),
                                    setTimer = setTimeout, clearTimer = clearTimeout }) {
  /** @type {number | null} */
  let since = null;
  /** @type {"waiting" | "gone" | null} */
  let line = null;
  let timer = /** @type {any} */ (null);

  /** @param {"waiting" | "gone" | null} next */
  function become(next) {
    if (next === line) return;
    line = next;
    changed(line);
  }

  function stop() { if (timer) clearTimer(timer); timer = null; }

  function check() {
    timer = null;
    if (line !== "gone") become(kernelLine(since, now(), lostAfter()));
    schedule();
  }

  function schedule() {
    if (timer || since === null || line === "gone") return;
    const lost = lostAfter();
    const due = since + (line === "waiting" ? GONE_AFTER_LOST * lost : lost);
    timer = setTimer(check, Math.max(0, due - now()));
  }

  return {
    sent() { if (since === null) { since = now(); schedule(); } },
    answered() { since = null; stop(); become(null); },
    failed() { stop(); become("gone"); },
    get line() { return line; },
    close: stop,
  };
}

/**
 * @typedef {string | {tag: "a" | "b" | "i", href?: string, children: NoticeNode[]}} NoticeNode
 */

const ENTITIES = /** @type {Object<string, string>} */ (
  { amp: "&", lt: "<", gt: ">", quot: "\"", apos: "'", nbsp: "\u00a0" });

/** @param {string} text with HTML's character references @returns {string} */
export function unescapeHtml(text) {
  return text.replace(/&(#x[0-9a-f]+|#\d+|[a-z]+);/gi, (all, name) => {
    if (name[0] === "#") {
      const code = name[1] === "x" || name[1] === "X" ? parseInt(name.slice(2), 16)
                                                     : parseInt(name.slice(1), 10);
      return code > 0 && code <= 0x10ffff ? String.fromCodePoint(code) : all;
    }
    return ENTITIES[name.toLowerCase()] ?? all;
  });
}

/** @param {string} href @returns {boolean} a link the notice may carry (no script) */
function safeHref(href) {
  const scheme = /^\s*([a-z][a-z0-9+.-]*):/i.exec(href);
  return !scheme || ["http", "https", "mailto"].includes(scheme[1].toLowerCase());
}

/**
 * The `notice` trait's HTML as a tree the page builds itself: text, and
 * the elements a (with a safe href), b and i; every other tag is left out
 * (its text stays; a script's or style's goes too), so no markup of the
 * notice runs or loads anything.
 * @param {string} html @returns {NoticeNode[]}
 */
export function parseNotice(html) {
  /** @type {NoticeNode[]} */
  const top = [];
  /** @type {{tag: string, children: NoticeNode[]}[]} */
  const open = [{ tag: "", children: top }];
  const pattern = /<(\/?)([a-z][a-z0-9]*)\b((?:[^>"']|"[^"]*"|'[^']*')*)>|<!--[\s\S]*?-->/gi;
  let at = 0;
  const text = (/** @type {string} */ t) => { if (t) open[open.length - 1].children.push(unescapeHtml(t)); };
  for (let match; (match = pattern.exec(html));) {
    text(html.slice(at, match.index));
    at = pattern.lastIndex;
    const [, closing, name = "", attributes = ""] = match;
    const tag = name.toLowerCase();
    if (!closing && (tag === "script" || tag === "style")) { // their text is no text
      const end = html.toLowerCase().indexOf(`</${tag}`, at);
      at = pattern.lastIndex = end < 0 ? html.length : end;
      continue;
    }
    if (tag !== "a" && tag !== "b" && tag !== "i") continue;
    if (closing) {
      const depth = open.map((o) => o.tag).lastIndexOf(tag);
      if (depth > 0) open.length = depth;
      continue;
    }
    /** @type {{tag: any, href?: string, children: NoticeNode[]}} */
    const node = { tag, children: [] };
    const href = /\bhref\s*=\s*(?:"([^"]*)"|'([^']*)'|([^\s"'>]+))/i.exec(attributes);
    if (tag === "a" && href) {
      const value = unescapeHtml(href[1] ?? href[2] ?? href[3] ?? "");
      if (safeHref(value)) node.href = value;
    }
    open[open.length - 1].children.push(node);
    open.push(node);
  }
  text(html.slice(at));
  return top;
}

/** @param {NoticeNode[]} nodes @returns {string} their text */
export function noticeText(nodes) {
  return nodes.map((n) => (typeof n === "string" ? n : noticeText(n.children))).join("");
}

/** @param {Document} doc @param {NoticeNode[]} nodes @returns {Node[]} */
function noticeNodes(doc, nodes) {
  return nodes.map((node) => {
    if (typeof node === "string") return doc.createTextNode(node);
    const el = doc.createElement(node.tag);
    if (node.tag === "a" && node.href !== undefined) {
      el.setAttribute("href", node.href);
      el.setAttribute("target", "_blank");
      el.setAttribute("rel", "noopener");
    }
    el.append(...noticeNodes(doc, node.children));
    return el;
  });
}

/**
 * A word of the page in the figure's language: `words` (English ->
 * translation, the kernel's), English where it has none.
 * @param {any} words @param {string} english @returns {string}
 */
export function translate(words, english) {
  const word = words && typeof words === "object" ? words[english] : undefined;
  return typeof word === "string" && word ? word : english;
}

/**
 * The message line (the `message` trait) and the note under the figure:
 * the page's own line about its kernel if there is one, else the `notice`
 * trait. Both hidden when empty.
 * @param {Document} doc
 */
export function createLines(doc) {
  const message = doc.createElement("div");
  message.className = "splinekit-message";
  message.setAttribute("role", "status");
  message.hidden = true;
  const note = doc.createElement("div");
  note.className = "splinekit-note";
  note.setAttribute("aria-live", "polite");
  note.hidden = true;
  return {
    message, note,
    /** @param {any} value the `message` trait, {text, error} */
    showMessage(value) {
      const text = value && typeof value.text === "string" ? value.text : "";
      message.textContent = text;
      message.classList.toggle("error", !!(value && value.error));
      message.hidden = !text;
    },
    /** @param {string | null} line the page's own line (translated), or null
     *  @param {any} notice the `notice` trait's HTML */
    showNote(line, notice) {
      if (line) note.replaceChildren(doc.createTextNode(line));
      else note.replaceChildren(...noticeNodes(doc, parseNotice(typeof notice === "string" ? notice : "")));
      note.hidden = !note.textContent;
    },
  };
}

// -- anywidget's entry ---------------------------------------------------------------------

/** The figure's look, like JupyterLab's widgets (its variables, with fallbacks for a plain page). */
const STYLE = `
.splinekit-figure { font-family: var(--jp-ui-font-family, system-ui, -apple-system, "Segoe UI",
    Roboto, Helvetica, Arial, sans-serif); font-size: var(--jp-widgets-font-size, 13px);
  color: var(--jp-ui-font-color1, rgba(0, 0, 0, 0.87)); line-height: 1.3; }
.splinekit-controls { display: flex; flex-wrap: wrap; align-items: flex-start; gap: 4px 24px;
  margin: 0 0 6px; }
.splinekit-controls[hidden], .splinekit-message[hidden], .splinekit-note[hidden] { display: none; }
.splinekit-group { display: flex; flex-direction: column; gap: 4px; min-width: 0; }
.splinekit-control { display: flex; align-items: center; gap: 6px; box-sizing: border-box;
  min-height: var(--jp-widgets-inline-height, 28px); }
.splinekit-control.disabled { opacity: 0.6; }
.splinekit-label { flex: 0 0 auto; min-width: var(--jp-widgets-inline-label-width, 80px);
  text-align: right; white-space: nowrap; overflow: hidden; text-overflow: ellipsis; }
.splinekit-label:empty { display: none; }
.splinekit-control[data-kind=checkbox] .splinekit-label { display: inline-flex; align-items: center;
  gap: 6px; text-align: left; min-width: 0; cursor: pointer; }
.splinekit-control input[type=range] { width: var(--jp-widgets-slider-width, 160px); margin: 0 4px;
  accent-color: var(--jp-brand-color1, #2196f3); }
.splinekit-control input[type=checkbox] { margin: 0; accent-color: var(--jp-brand-color1, #2196f3); }
.splinekit-readout { min-width: 3.5em; font-variant-numeric: tabular-nums; white-space: nowrap; }
.splinekit-control select { font: inherit; color: var(--jp-widgets-input-color,
    var(--jp-ui-font-color1, #000)); background: var(--jp-widgets-input-background-color,
    var(--jp-layout-color1, #fff)); border: var(--jp-widgets-input-border-width, 1px) solid
    var(--jp-widgets-input-border-color, var(--jp-border-color1, #9e9e9e));
  border-radius: 0; min-width: 148px; padding: 2px 4px; box-sizing: border-box; }
.splinekit-control select:not([multiple]) { height: var(--jp-widgets-inline-height, 28px); }
.splinekit-toggle { display: inline-flex; flex-wrap: wrap; gap: 2px; }
.splinekit-toggle-button { font: inherit; color: var(--jp-ui-font-color1, rgba(0, 0, 0, 0.8));
  background: var(--jp-layout-color2, #eee); border: 0; border-radius: 0; padding: 0 12px;
  height: var(--jp-widgets-inline-height, 28px); cursor: pointer; }
.splinekit-toggle-button:hover:not(:disabled) { box-shadow: 0 1px 2px rgba(0, 0, 0, 0.25); }
.splinekit-toggle-button[aria-pressed=true] { background: var(--jp-layout-color3, #bdbdbd);
  box-shadow: inset 0 1px 3px rgba(0, 0, 0, 0.25); }
.splinekit-toggle-button:disabled { cursor: default; }
.splinekit-control select:focus-visible, .splinekit-toggle-button:focus-visible,
.splinekit-control input:focus-visible { outline: 1px solid
    var(--jp-widgets-input-focus-border-color, #64b5f6); outline-offset: 1px; }
.splinekit-readout-html { font-variant-numeric: tabular-nums; }
.splinekit-readout-html table { border-collapse: collapse; }
.splinekit-readout-html th, .splinekit-readout-html td { padding: 1px 6px; text-align: right; }
.splinekit-message { margin: 2px 0 4px; white-space: pre-wrap; }
.splinekit-message.error { color: var(--jp-error-color1, #d32f2f); }
.splinekit-note { margin: 4px 0 0; color: var(--jp-ui-font-color2, rgba(0, 0, 0, 0.54)); }
.splinekit-note a { color: var(--jp-content-link-color, #1976d2); }
`;

/**
 * The figure's style sheet in `doc`, once (id "splinekit-style"), or in the
 * shadow root that holds `el`.
 * @param {Document} doc @param {HTMLElement} [el]
 */
function injectStyle(doc, el) {
  // a front end that draws each widget in a shadow root (marimo) keeps the
  // document's style sheets out of it: the style goes into that root then
  const root = el && typeof el.getRootNode === "function" ? el.getRootNode() : null;
  const shadow = root && root.nodeType === 11 ? /** @type {ShadowRoot} */ (root) : null;
  if (shadow ? shadow.getElementById("splinekit-style") : doc.getElementById("splinekit-style")) {
    return;
  }
  const style = doc.createElement("style");
  style.id = "splinekit-style";
  style.textContent = STYLE;
  (shadow || doc.head || doc.documentElement).append(style);
}

/**
 * The two canvases in `el`, sized to the picture (device px) and its CSS size.
 * @param {HTMLElement} el
 */
function createCanvases(el) {
  const root = document.createElement("div");
  root.className = "splinekit-live";
  const base = document.createElement("canvas");
  base.className = "splinekit-live-base";
  const over = document.createElement("canvas");
  over.className = "splinekit-live-overlay";
  over.tabIndex = 0;
  over.setAttribute("role", "application");
  // keys pressed here are the figure's: no notebook shortcuts (JupyterLab, Notebook 7)
  over.setAttribute("data-lm-suppress-shortcuts", "true");
  over.setAttribute("data-p-suppress-shortcuts", "true");
  over.setAttribute("aria-label",
    "live figure: drag a point, or Tab to a point and move it with the arrow keys");
  root.append(base, over);
  el.append(root);
  /** @param {number} width @param {number} height @param {number} cssWidth @param {number} cssHeight */
  function size(width, height, cssWidth, cssHeight) {
    for (const canvas of [base, over]) {
      if (canvas.width !== width) canvas.width = width;
      if (canvas.height !== height) canvas.height = height;
      canvas.style.width = `${cssWidth}px`;
      canvas.style.height = `${cssHeight}px`;
    }
    root.style.width = `${cssWidth}px`;
    root.style.height = `${cssHeight}px`;
  }
  const surface = {
    /** @param {{clientX: number, clientY: number}} event */
    point(event) {
      const box = over.getBoundingClientRect();
      return [(event.clientX - box.left) * over.width / box.width,
              (event.clientY - box.top) * over.height / box.height,
              event.clientX - box.left, event.clientY - box.top];
    },
    focus() { over.focus({ preventScroll: true }); },
    blur() { over.blur(); },
    /** @param {number} id the drag goes on outside the figure (a made-up event has no pointer) */
    capture(id) { try { over.setPointerCapture(id); } catch (error) { /* not capturable */ } },
    /** @param {number} id */
    release(id) { if (over.hasPointerCapture(id)) over.releasePointerCapture(id); },
  };
  return { root, base, over, size, surface,
           baseContext: /** @type {CanvasRenderingContext2D} */ (base.getContext("2d")),
           overContext: /** @type {CanvasRenderingContext2D} */ (over.getContext("2d")) };
}

/**
 * The picture the kernel rendered, onto the base canvas: decoded, shown when
 * it is still the newest, answered (`image-ack`) either way.
 * @param {any} model @param {ReturnType<typeof createCanvases>} canvases
 * @param {(m: Message) => void} sendNow @param {(meta: PictureMeta) => void} shown
 */
function createPictures(model, canvases, sendNow, shown) {
  let shownVersion = -1;
  let newestVersion = -1;
  async function take() {
    // on a change of either trait: the same picture twice changes only its meta
    const view = model.get("image");
    const next = model.get("image_meta") || {};
    if (!view || !view.byteLength || next.version === undefined) return;
    if (next.version <= newestVersion) return; // taken already
    newestVersion = next.version;
    let bitmap;
    try {
      bitmap = await createImageBitmap(new Blob([view], { type: "image/png" }));
    } catch (error) {
      sendNow({ type: "image-ack", version: next.version, error: String(error) });
      return;
    }
    if (next.version > shownVersion && next.version >= newestVersion) {
      const dpr = next.scale / (next.fit || 1);
      canvases.size(next.width, next.height, next.width / dpr, next.height / dpr);
      const ctx = canvases.baseContext;
      ctx.setTransform(1, 0, 0, 1, 0, 0);
      ctx.clearRect(0, 0, canvases.base.width, canvases.base.height);
      ctx.drawImage(bitmap, 0, 0);
      shownVersion = next.version;
      shown(next);
    }
    bitmap.close();
    sendNow({ type: "image-ack", version: next.version });
  }
  return { take, get shownVersion() { return shownVersion; } };
}

/**
 * Tells the kernel the page's device pixel ratio and how much of its natural
 * width the figure has (once, and on a change), so that it renders the
 * picture at the page's resolution. Returns a function that stops it.
 * @param {HTMLElement} el @param {() => Scene} scene @param {(m: Message) => void} sendNow
 */
function reportView(el, scene, sendNow) {
  let last = "";
  function report() {
    const dpr = window.devicePixelRatio || 1;
    const natural = scene().width || 0;
    const room = el.parentElement ? el.parentElement.clientWidth : 0;
    const fit = natural && room && room < natural ? room / natural : 1;
    const view = `${dpr} ${fit}`;
    if (view === last) return; // a resize that changes nothing
    last = view;
    sendNow({ type: "view", dpr, fit });
  }
  let timer = /** @type {any} */ (null);
  const resized = new ResizeObserver(() => {
    clearTimeout(timer);
    timer = setTimeout(report, 150);
  });
  if (el.parentElement) resized.observe(el.parentElement);
  /** @type {MediaQueryList | null} */
  let ratio = null;
  function watchRatio() {
    ratio = window.matchMedia(`(resolution: ${window.devicePixelRatio || 1}dppx)`);
    ratio.addEventListener("change", onRatio, { once: true });
  }
  function onRatio() { report(); watchRatio(); }
  watchRatio();
  report();
  return () => {
    resized.disconnect();
    if (ratio) ratio.removeEventListener("change", onRatio);
    clearTimeout(timer);
  };
}

/**
 * What a test (or the curious) reads of the page: the counters, what it
 * shows as data, its controls' values as shown and the note's text.
 * @param {Figure} figure @param {any} outbox @param {any} pointer @param {any} pictures
 * @param {Object<string, number>} stats
 * @param {{controls: () => Object<string, any>, note: () => string}} panel
 */
function probe(figure, outbox, pointer, pictures, stats, panel) {
  return {
    stats,
    controls: panel.controls,
    note: panel.note,
    snapshot() {
      const meta = figure.meta;
      return {
        image_version: pictures.shownVersion,
        update_seq: figure.updateSeq,
        dragging: pointer.dragging,
        unsent: outbox.unsent,
        in_flight: outbox.inFlight,
        points: JSON.parse(JSON.stringify(figure.points)),
        selected: figure.kernelSelected(),
        layers: figure.layers.map((layer) => {
          const V = project(figure.vertices(layer), meta && meta.axes[layer.axes]);
          return { id: layer.id, source: layer.source, visible: figure.isVisible(layer),
                   style: layer.style,
                   vertices: V ? V.map(([x, y]) => [Number.isFinite(x) ? x : null,
                                                    Number.isFinite(y) ? y : null]) : null };
        }),
      };
    },
  };
}

/**
 * The model's side of the controls and the lines: the controls drawn from
 * `controls` and `values`, the page's values saved back (`values`, and
 * `points` after a release), the message line, and the note: the watch of
 * the kernel's answers, or the `notice`. `gone(yes)` is told when the
 * kernel goes or comes back. Returns the parts and the model events it hears.
 * @param {any} model @param {Document} doc
 * @param {{send: (m: Message) => void, gone: (yes: boolean) => void}} hooks
 */
function createPanel(model, doc, hooks) {
  let lost = false;
  const watch = createKernelWatch({
    lostAfter: () => (model.get("pacing") || {}).lost_after_ms,
    changed(line) {
      if ((line === "gone") !== lost) { lost = line === "gone"; hooks.gone(lost); }
      showNote();
    },
  });
  /** @param {string} name @param {any} value sets the trait and saves it (not to a kernel gone) */
  function save(name, value) {
    if (lost) return;
    try {
      model.set(name, value);
      model.save_changes();
    } catch (error) {
      watch.failed();
    }
  }
  /** @type {Map<string, number>} when the page last asked for a slider's table */
  const asked = new Map();
  const controls = createControls(doc, {
    moved: (name, value) => hooks.send({ type: "control", name, value }),
    near(name) { // each time again (the kernel makes the last ones asked for), once a second
      const time = performance.now();
      if (lost || time - (asked.get(name) ?? -Infinity) < 1000) return;
      asked.set(name, time);
      hooks.send({ type: "tables", names: [name] });
    },
    set: (name, value) => save("values", { ...(model.get("values") || {}), [name]: value }),
  });
  const lines = createLines(doc);
  function showNote() {
    const line = watch.line ? translate(model.get("words"), LINES[watch.line]) : null;
    lines.showNote(line, model.get("notice"));
  }
  const build = () => controls.build(controlSpecs(model.get("controls")), model.get("values") || {});
  /** @type {[string, () => void][]} */
  const events = [
    ["change:controls", build],
    ["change:values", () => controls.show(model.get("values") || {})],
    ["change:message", () => lines.showMessage(model.get("message"))],
    ["change:notice", showNote], ["change:words", showNote],
  ];
  build();
  lines.showMessage(model.get("message"));
  showNote();
  return {
    controls, lines, watch, events,
    /** @param {string} target @param {Point[]} points that target's, after a release */
    savePoints(target, points) {
      save("points", { ...(model.get("points") || {}), [target]: points });
    },
  };
}

// -- sliders answered in the page -----------------------------------------------------------

/** The traits a figure shows, in the order the page takes them (scene first). */
const SHOWN = ["scene", "weights", "weights_index", "update", "image", "image_meta",
               "controls", "values", "message", "notice", "points"];

/** @param {any} view a DataView (bytes trait) @returns {Uint8Array} */
function bytesOf(view) {
  return view && view.buffer ? new Uint8Array(view.buffer, view.byteOffset, view.byteLength)
    : new Uint8Array(0);
}

/** What counts up with every publish, or is the page's own, per trait. */
const COUNTERS = /** @type {Object<string, string[]>} */ (
  { update: ["seq"], image_meta: ["version", "fit"], weights_index: ["version"] });

/** @param {string} name @param {any} value the trait without its counters */
function uncounted(name, value) {
  const counters = COUNTERS[name];
  if (!counters || !value || typeof value !== "object") return value;
  const out = { ...value };
  for (const key of counters) delete out[key];
  return out;
}

/**
 * Whether two values of trait `name` show the same (counters aside: an
 * update's `seq`, a picture's and the weights' `version`, the picture's `fit`).
 * @param {string} name @param {any} a @param {any} b
 */
export function sameShown(name, a, b) {
  if (name === "image" || name === "weights") {
    const x = bytesOf(a);
    const y = bytesOf(b);
    if (x.length !== y.length) return false;
    for (let i = 0; i < x.length; i++) if (x[i] !== y[i]) return false;
    return true;
  }
  return JSON.stringify(uncounted(name, a)) === JSON.stringify(uncounted(name, b));
}

/**
 * The page's picture versions, counting up across the models that send
 * pictures (the kernel's, the tables'): a kernel's version is kept while it
 * is the newest; each version maps back to its model and its own number
 * (where the picture's ack goes).
 */
export function createPageVersions() {
  /** @type {Map<number, [any, number]>} */
  const versions = new Map();
  let last = -Infinity;
  /** @type {any[] | null} */ let seen = null;
  return {
    /**
     * @param {any} from the model @param {boolean} kernel whether it is the kernel's
     * @param {any} meta its picture's meta @returns {any} the meta with the page's version
     */
    meta(from, kernel, meta) {
      if (!meta || meta.version === undefined) return meta;
      if (seen && seen[0] === from && seen[1] === meta) return seen[2];
      const known = [...versions].find(([, [m, v]]) => m === from && v === meta.version);
      let version;
      if (known) version = known[0];
      else {
        version = kernel && meta.version > last ? meta.version : last + 1;
        last = version;
        versions.set(version, [from, meta.version]);
        if (versions.size > 64) versions.delete(/** @type {number} */ (versions.keys().next().value));
      }
      const made = version === meta.version ? meta : { ...meta, version };
      seen = [from, meta, made];
      return made;
    },
    /** @param {number} version the page's @returns {[any, number] | undefined} */
    route: (version) => versions.get(version),
  };
}

/**
 * An update as answering the page's messages up to `answered` (those the
 * tables answered): the same object while the update is the same.
 * @returns {(update: any, answered: number) => any}
 */
function createSeqLift() {
  /** @type {any} */ let of = null;
  /** @type {any} */ let made = null;
  return (update, answered) => {
    if (!update || !(answered > (update.seq || 0))) return update;
    if (of !== update) { of = update; made = { ...update, seq: answered }; }
    return made;
  };
}

/** @param {any} a @param {any} b whether two models show the same */
const showsSame = (a, b) => SHOWN.every((n) => sameShown(n, a.get(n), b.get(n)));

/** @param {number[] | undefined} stops @param {any} value the stop that is `value`, or null */
function stopIn(stops, value) {
  if (!stops || typeof value !== "number") return null;
  const found = stops.find((s) => Math.abs(s - value) <= 1e-9 * Math.max(1, Math.abs(value)));
  return found === undefined ? null : found;
}

/**
 * Whether the tables `l` show what the kernel's `model` shows, at the kernel's
 * value of slider `name` (the tables are moved there to see).
 * @param {any} l @param {string} name @param {any} model
 */
async function showsKernel(l, name, model) {
  const value = (model.get("values") || {})[name];
  if (stopIn(l.stops[name], value) === null && !same(value, (l.model.get("values") || {})[name])) {
    return false;
  }
  l.model.send({ type: "control", name, value });
  await l.model.ready;
  return showsSame(l.model, model);
}

/**
 * The tables' `event` reaches the page (`emit`) while they show (`showing()`);
 * their answers (`msg:custom`) always.
 * @param {any} tables @param {string} event @param {() => boolean} showing
 * @param {(event: string, ...args: any[]) => void} emit
 */
function listen(tables, event, showing, emit) {
  tables.on(event, (/** @type {any[]} */ ...args) => {
    if (event === "msg:custom" || showing()) emit(event, ...args);
  });
}

/**
 * The model of a `tables` message of the kernel: `static_model.js`'s, made
 * of the saved state in it, drawn to the room the kernel's picture has.
 * @param {any} statics the static model's module @param {any} message
 * @param {number} fit @returns {Promise<{model: any, stops: Object<string, number[]>}>}
 */
async function tablesModel(statics, message, fit) {
  const tables = statics.createStaticModel(message.state, { defer: (/** @type {any} */ f) => f() });
  tables.send({ type: "view", fit });
  await tables.ready;
  return { model: tables, stops: message.stops || {} };
}

/**
 * The kernel's model as the page uses it, with sliders answered in the page.
 *
 * The kernel sends a `tables` message for the sliders the page asked for: a
 * saved state of the figure (what it shows now) and what it shows at every
 * stop of each slider. A move of such a slider to one of its stops is then
 * answered by a model made of that state (`static_model.js`, the one a page
 * without a kernel uses) instead of the kernel, as long as that model shows
 * exactly what the kernel shows at the slider's kernel value (checked before
 * the first move, and again after every change from the kernel). Letting
 * the slider go sets `values` in the kernel, as always; once the kernel's
 * state is the one shown, the kernel's model shows again (nothing changes on
 * screen). A kernel that shows something else (it changed meanwhile) is
 * shown after `settleMs` without answers.
 * @param {any} model the kernel's (anywidget's) model
 * @param {{load?: (code: string) => Promise<any>, settleMs?: number,
 *          setTimer?: (f: () => void, ms: number) => any, clearTimer?: (t: any) => void}} [options]
 */
export function createAnswering(model, options = {}) {
  const load = options.load || ((code) => import(
    URL.createObjectURL(new Blob([code], { type: "text/javascript" }))));
  const { settleMs = 1000, setTimer = setTimeout, clearTimer = clearTimeout } = options;
  /** @type {Map<string, Set<Function>>} */
  const handlers = new Map();
  /** @type {{model: any, stops: Object<string, number[]>} | null} the tables' model */
  let local = null;
  /** @type {{model: any, stops: Object<string, number[]>} | null} newer tables, waiting */
  let newer = null;
  let source = model;
  let own = false; // the page sets a trait of the kernel's model
  let answered = 0; // the newest message the tables answered
  /** @type {string | null} the slider for which the tables were found to match the kernel */
  let matched = null;
  let queue = Promise.resolve(); // the order of the answers
  let pending = 0; // answers still in the queue
  /** @type {Promise<any> | null} */
  let module = null;
  let settle = /** @type {any} */ (null);
  /** @type {Object<string, {target: string, axis: number}>} sliders that move the selected point */
  let coordinates = {};
  const stats = { tables: 0, answered: 0, mismatches: 0, differing: /** @type {string[]} */ ([]) };
  const versions = createPageVersions();
  const lift = createSeqLift();
  /** @param {string} event @param {...any} args */
  function emit(event, ...args) {
    for (const handler of [...(handlers.get(event) || [])]) handler(...args);
  }
  /** @param {string} name */
  function get(name) {
    const value = source.get(name);
    if (name === "image_meta") return versions.meta(source, source === model, value);
    return name === "update" ? lift(value, answered) : value;
  }
  /** @param {any} next show `next`'s traits: the ones that differ change */
  function show(next) {
    if (next === source) return;
    const before = source;
    source = next;
    if (source === model && newer) { local = newer; newer = null; matched = null; }
    for (const name of SHOWN) {
      if (!sameShown(name, before.get(name), next.get(name))) emit(`change:${name}`, wrapper, get(name));
    }
  }
  /** @param {any} l @param {string} name whether `l` shows the kernel's state at its value */
  async function check(l, name) {
    const ok = await showsKernel(l, name, model) && local === l;
    if (!ok) {
      stats.mismatches += 1;
      stats.differing = SHOWN.filter((n) => !sameShown(n, l.model.get(n), model.get(n)));
      if (local === l && source !== l.model) local = null;
    }
    return ok;
  }
  /** @param {Message} message a control of the tables: answered by them, or by the kernel */
  function answer(message) {
    pending += 1;
    queue = queue.then(async () => {
      const l = local;
      const name = message.name;
      let usable = !!l && stopIn(l.stops[name], message.value) !== null;
      if (usable && matched !== name) usable = await check(/** @type {any} */ (l), name);
      if (usable) matched = name;
      if (!usable || !l) {
        if (source !== model) show(model);
        model.send(message);
        return;
      }
      show(l.model);
      l.model.send(message);
      await l.model.ready;
      if (Number.isSafeInteger(message.seq)) answered = Math.max(answered, Number(message.seq));
      stats.answered += 1;
      clearTimer(settle); // the kernel's state comes back, or shows anyway after a while
      settle = setTimer(() => { settle = null; matched = null; show(model); }, settleMs);
    }).catch(() => { if (source !== model) show(model); model.send(message); })
      .finally(() => { pending -= 1; });
  }
  /** @param {any} message the kernel's tables */
  async function takeTables(message) {
    try {
      module = module || load(message.module);
      const l = await tablesModel(await module, message, (model.get("image_meta") || {}).fit || 1);
      for (const event of handlers.keys()) listen(l.model, event, () => source === l.model, emit);
      stats.tables += 1;
      coordinates = message.coordinates || {};
      if (local && source === local.model) newer = l;
      else { local = l; matched = null; }
    } catch (error) {
      module = null; // the kernel's answers go on
    }
  }
  /** @param {string} event @returns {(...args: any[]) => void} */
  function fromKernel(event) {
    return (...args) => {
      if (event === "msg:custom" && args[0] && args[0].type === "tables") takeTables(args[0]);
      else if (event === "msg:custom" || (own && source === model)) emit(event, ...args);
      else if (own) return;
      else {
        matched = null; // the kernel changed: the tables are checked again before use
        if (source === model) emit(event, ...args);
        else if (local && source === local.model && showsSame(local.model, model)) {
          clearTimer(settle); settle = null;
          show(model); // the kernel caught up: the same on screen
        }
      }
    };
  }
  const wrapper = {
    get,
    /** @param {string} name @param {any} value */
    set(name, value) { own = true; try { model.set(name, value); } finally { own = false; } },
    save_changes() { model.save_changes(); },
    /** @param {Message} message */
    send(message) {
      const known = message && message.type === "image-ack" && versions.route(message.version);
      if (known) known[0].send({ ...message, version: known[1] });
      else if (message && message.type === "control" && local && local.stops[message.name]) {
        answer(message);
      } else if (message && message.type === "control" && pending) { // after the answers before it
        queue = queue.then(() => { show(model); model.send(message); }).catch(() => {});
      } else {
        if (message && message.type === "control") show(model);
        model.send(message);
      }
    },
    /** @param {string} event @param {Function} handler */
    on(event, handler) {
      if (!handlers.has(event)) {
        handlers.set(event, new Set());
        model.on(event, fromKernel(event));
        const tables = local && local.model;
        if (tables) listen(tables, event, () => source === tables, emit);
      }
      /** @type {Set<Function>} */ (handlers.get(event)).add(handler);
    },
    /** @param {string} event @param {Function} handler */
    off(event, handler) { const set = handlers.get(event); if (set) set.delete(handler); },
    /** @param {string} name @returns {{target: string, axis: number} | null} the
     * coordinate of the selected point that slider `name` moves (the page moves it too) */
    coordinate: (name) => coordinates[name] || null,
    /** what the tables did (for tests and the curious) */
    get answering() {
      return { ...stats, sliders: local ? Object.keys(local.stops) : [], coordinates: Object.keys(
        coordinates), showing: source === model ? "kernel" : "tables" };
    },
  };
  return wrapper;
}

/** @param {any} a @param {any} b */
function same(a, b) {
  return JSON.stringify(a) === JSON.stringify(b);
}

/** @param {{model: any, el: HTMLElement}} context */
function render({ model: kernel, el }) {
  const model = createAnswering(kernel);
  const doc = el.ownerDocument || document;
  injectStyle(doc, el);
  const frame = doc.createElement("div");
  frame.className = "splinekit-figure";
  el.append(frame);
  const figure = createFigure();
  const stats = { draws: 0, lastDraw: 0, draw_ms: 0, sent: 0, acks: 0, images: 0, updates: 0 };
  const panel = createPanel(model, doc, {
    send(m) { if (!movedPoint(m)) outbox.send(m); },
    gone(yes) { figure.gone = yes; outbox.setKernel(!yes); requestDraw(); },
  });
  frame.append(panel.controls.root, panel.lines.message);
  const canvases = createCanvases(frame);
  frame.append(panel.lines.note);
  const painter = createPainter(canvases.overContext);
  const outbox = createOutbox({
    transport(message) {
      try { model.send(message); } catch (error) { panel.watch.failed(); return; }
      if (message.seq !== undefined) panel.watch.sent(); // numbered: an answer is due
    },
    pacing: () => model.get("pacing"),
    moveInterval(target) {
      const info = figure.target(target);
      if (info && !info.local) return 0;
      const interval = figure.scene.move_interval_ms;
      return interval === undefined ? 0 : interval;
    },
    stats,
  });

  function draw() {
    const began = performance.now();
    stats.draws += 1;
    stats.lastDraw = began;
    const meta = figure.meta;
    painter.paint(meta ? figure.drawn() : [], meta ? meta.pixels_per_point : 1);
    stats.draw_ms += performance.now() - began;
  }
  let drawQueued = false;
  function requestDraw() {
    // changes from the kernel: drawn once in the next frame, however many came
    if (drawQueued) return;
    drawQueued = true;
    requestAnimationFrame(() => { drawQueued = false; draw(); });
  }

  /** @param {Message} message to the kernel; a release also sets the `points` trait */
  function send(message) {
    outbox.send(message);
    const P = message.type === "release" ? figure.points[message.target] : null;
    if (P) panel.savePoints(message.target, releasedPoints(P, message.index, message.xy));
  }
  /** @type {Input} */
  const input = { figure, send, draw, surface: canvases.surface };
  /**
   * A slider that moves a coordinate of the selected point moves it as a drag
   * does: in the page at once, the kernel told as the scene says (a move, paced;
   * none when nothing it draws follows); letting the slider go sets its value.
   * @param {Message} message @returns {boolean} whether it was such a move
   */
  function movedPoint(message) {
    const moved = message.type === "control" && model.coordinate(message.name);
    const P = moved && figure.points[moved.target];
    const index = moved ? figure.selected[moved.target] : undefined;
    const info = moved && figure.target(moved.target);
    if (!moved || !P || !info || !info.local || index === undefined || !P[index]
        || !Number.isFinite(message.value)) return false;
    const xy = P[index].slice();
    xy[moved.axis] = message.value;
    moveLocal(input, moved.target, index, xy);
    outbox.send({ type: "move", target: moved.target, index, xy });
    return true;
  }
  const pointer = createPointer(input);
  const keyboard = createKeyboard(input);
  const pictures = createPictures(model, canvases, (m) => outbox.sendNow(m), (meta) => {
    figure.takePicture(meta);
    painter.forget();
    stats.images += 1;
    draw();
  });

  function takeScene() {
    figure.takeScene(model.get("scene"));
    painter.forget();
    const scene = figure.scene;
    if (!figure.meta && scene.width && scene.height) {
      const dpr = window.devicePixelRatio || 1;
      canvases.size(Math.round(scene.width * dpr), Math.round(scene.height * dpr),
                    scene.width, scene.height);
    }
  }
  const takeWeights = () => figure.takeWeights(model.get("weights_index") || {},
                                               floats(model.get("weights")));
  function takeUpdate() {
    stats.updates += 1;
    figure.takeUpdate(model.get("update") || {},
                      (seq) => pointer.dragging || outbox.ahead(seq));
  }
  function acknowledged() {
    outbox.acknowledged();
    panel.watch.answered();
    if (outbox.inFlight > 0) panel.watch.sent(); // others still wait for theirs
  }

  const over = canvases.over;
  /** @type {[string, (event: any) => void][]} */
  const listeners = [
    ["pointerdown", pointer.down], ["pointermove", pointer.move],
    ["pointerup", pointer.up], ["pointercancel", pointer.up],
    ["keydown", keyboard.key], ["keyup", keyboard.keyUp], ["focus", keyboard.focus],
    ["contextmenu", (event) => { if (pointer.dragging) event.preventDefault(); }],
  ];
  for (const [type, handler] of listeners) over.addEventListener(type, handler);
  /** @type {[string, (message?: any) => void][]} */
  const events = [
    ["msg:custom", (message) => { if (message && message.type === "ack") acknowledged(); }],
    ["change:scene", () => { takeScene(); requestDraw(); }],
    ["change:weights", () => { takeWeights(); requestDraw(); }],
    ["change:weights_index", () => { takeWeights(); requestDraw(); }],
    ["change:update", () => { takeUpdate(); requestDraw(); }],
    ["change:pacing", () => outbox.pump()],
    ["change:image", pictures.take], ["change:image_meta", pictures.take],
    ...panel.events,
  ];
  for (const [name, handler] of events) model.on(name, handler);

  takeScene();
  takeWeights();
  takeUpdate();
  pictures.take();
  const stopView = reportView(el, () => figure.scene, (m) => outbox.sendNow(m));
  // for tests and for the curious: what the page shows, as data
  /** @type {any} */ (canvases.root).__splinekit = probe(figure, outbox, pointer, pictures, stats, {
    controls: () => panel.controls.values(),
    note: () => panel.lines.note.textContent || "",
  });
  /** @type {any} */ (canvases.root).__splinekit.answering = () => model.answering;

  return () => {
    for (const [type, handler] of listeners) over.removeEventListener(type, handler);
    for (const [name, handler] of events) model.off(name, handler);
    stopView();
    outbox.close();
    panel.watch.close();
  };
}

export default { render };
