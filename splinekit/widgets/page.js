// splinekit live figure, the page's side (an anywidget front-end module).
//
// Two canvases, one over the other:
//   base    the picture matplotlib rendered in the kernel (the background), at
//           the page's device pixel ratio;
//   overlay the moving artists ("layers"), drawn here in their matplotlib
//           styles; it takes the pointer and the keyboard.
// A layer's vertices are W @ P (W from the kernel, P the draggable points the
// page moves itself), P[selected], or data the kernel sent. Pointer moves
// redraw the overlay at once; messages to the kernel are paced: at most two
// unanswered, consecutive moves merged (the newest wins), none at all while
// dragging when nothing the kernel computes moves. No build step, no
// dependencies.

const IN_FLIGHT = 2;
const LOST_AFTER_MS = 2000;
const DOUBLE_MS = 400;
const DOUBLE_CSS_PX = 8;

function rgba(c) {
  return c ? `rgba(${Math.round(c[0] * 255)},${Math.round(c[1] * 255)},` +
             `${Math.round(c[2] * 255)},${c[3]})` : null;
}

function markerPath(marker, ppp) {
  // matplotlib path codes: 1 MOVETO, 2 LINETO, 3 CURVE3, 4 CURVE4, 79 CLOSEPOLY;
  // vertices in points with y up; the canvas has y down
  const path = new Path2D();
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

// -- scatters and texts (layers of a PathCollection or a Text) ----------------------
const unitPaths = new WeakMap(); // style -> Path2D of its marker at size 1 pt

function perPoint(list, i) {
  // matplotlib repeats a collection's shorter property lists
  return list && list.length ? list[i % list.length] : null;
}

function drawScatter(ctx, style, px, ppp) {
  // one marker path scaled by sqrt(size) points per point, face then edge
  let unit = unitPaths.get(style);
  if (!unit) { unit = markerPath(style, 1); unitPaths.set(style, unit); }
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
    if (face) { ctx.fillStyle = rgba(face); ctx.fill(unit); }
    if (edge && width > 0) {
      ctx.lineWidth = width * ppp / k;
      ctx.strokeStyle = rgba(edge);
      ctx.stroke(unit);
    }
  }
  ctx.setTransform(base);
}

const TEXT_ALIGN = { left: "left", center: "center", right: "right" };
const TEXT_BASELINE = { baseline: "alphabetic", center_baseline: "middle", center: "middle",
                        top: "top", bottom: "bottom" };

function drawText(ctx, style, px, ppp) {
  // at each vertex (the anchor), shifted by the offset in points (y up)
  if (!style.text || !style.color) return;
  const size = style.size * ppp;
  ctx.font = `${style.style} ${style.weight} ${size}px "${style.family}", sans-serif`;
  ctx.fillStyle = rgba(style.color);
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
    lines.forEach((line, j) => ctx.fillText(line, 0, first + j * step));
    ctx.restore();
  }
}

const PAINTERS = { scatter: drawScatter, text: drawText };

function floats(view) {
  if (!view || !view.byteLength) return new Float64Array(0);
  // copy: a buffer from the socket need not be 8-byte aligned
  const bytes = new Uint8Array(view.buffer, view.byteOffset, view.byteLength);
  return new Float64Array(bytes.slice().buffer);
}

function render({ model, el }) {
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
  const bctx = base.getContext("2d");
  const octx = over.getContext("2d");

  // -- what the kernel sent --------------------------------------------------
  let scene = model.get("scene") || {};
  let layers = [];
  let meta = null; // of the picture on the base canvas
  let shownVersion = -1;
  let newestVersion = -1;
  let updateSeq = 0;
  const points = {}; // target -> [[x, y], ...]
  const selected = {}; // target -> index
  let kernelSelects = new Set(); // the targets whose selection the kernel keeps
  let visible = {};
  let data = {};
  let weights = {}; // layer -> {rows, cols, values}
  const markers = new Map(); // layer id -> [ppp, Path2D]

  // -- what the page is doing -----------------------------------------------
  let drag = null; // {target, index, axes, pointerId, moved}
  let lastDown = null; // {time, x, y} of the last pointerdown, in CSS px
  let focusTarget = null;
  const out = { queue: [], inFlight: 0, sentAt: 0, seq: 0, lastMove: 0, timer: null,
                pointSeq: 0 };
  const stats = { draws: 0, lastDraw: 0, draw_ms: 0, sent: 0, acks: 0, images: 0, updates: 0 };

  function sizeCanvases(width, height, cssWidth, cssHeight) {
    for (const canvas of [base, over]) {
      if (canvas.width !== width) canvas.width = width;
      if (canvas.height !== height) canvas.height = height;
      canvas.style.width = `${cssWidth}px`;
      canvas.style.height = `${cssHeight}px`;
    }
    root.style.width = `${cssWidth}px`;
    root.style.height = `${cssHeight}px`;
  }

  function takeScene() {
    scene = model.get("scene") || {};
    layers = (scene.layers || []).slice().sort((a, b) => a.style.zorder - b.style.zorder);
    markers.clear();
    if (!meta && scene.width) {
      const dpr = window.devicePixelRatio || 1;
      sizeCanvases(Math.round(scene.width * dpr), Math.round(scene.height * dpr),
                   scene.width, scene.height);
    }
  }

  function takeWeights() {
    const index = model.get("weights_index") || {};
    const values = floats(model.get("weights"));
    weights = {};
    for (const [id, [offset, rows, cols]] of Object.entries(index.layers || {})) {
      weights[id] = { rows, cols, values: values.subarray(offset, offset + rows * cols) };
    }
  }

  function unsentPointChange() {
    return out.queue.some((m) => m.type !== "view" && m.type !== "image-ack");
  }

  function takeUpdate() {
    const update = model.get("update") || {};
    stats.updates += 1;
    updateSeq = update.seq || 0;
    visible = update.visible || {};
    // vertices as JSON (2-D, or 3-D for a line in 3-D axes): a break of a
    // line (NaN) comes as null
    data = {};
    for (const [id, V] of Object.entries(update.data || {})) {
      data[id] = V.map((row) => row.map((c) => (c === null ? NaN : c)));
    }
    // the kernel's points and selection, unless the page is ahead of them
    // (a drag, or moves not yet answered): at rest it shows exactly the kernel's
    const current = !drag && !unsentPointChange() && updateSeq >= out.pointSeq;
    for (const [name, list] of Object.entries(update.points || {})) {
      if (current || !(name in points)) points[name] = list.map((p) => p.slice());
    }
    kernelSelects = new Set(Object.keys(update.selected || {}));
    for (const [name, index] of Object.entries(update.selected || {})) {
      if (current || !(name in selected)) selected[name] = index;
    }
  }

  // -- the picture ------------------------------------------------------------
  async function takeImage() {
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
      send({ type: "image-ack", version: next.version, error: String(error) }, false);
      return;
    }
    if (next.version > shownVersion && next.version >= newestVersion) {
      const dpr = next.scale / (next.fit || 1);
      sizeCanvases(next.width, next.height, next.width / dpr, next.height / dpr);
      bctx.setTransform(1, 0, 0, 1, 0, 0);
      bctx.clearRect(0, 0, base.width, base.height);
      bctx.drawImage(bitmap, 0, 0);
      shownVersion = next.version;
      meta = next;
      markers.clear();
      stats.images += 1;
      draw();
    }
    bitmap.close();
    send({ type: "image-ack", version: next.version }, false);
  }

  function vertices(layer) {
    const P = points[layer.target];
    if (layer.source === "selected") {
      const i = selected[layer.target];
      return P && i !== undefined && i < P.length ? [P[i]] : [];
    }
    if (layer.source === "weights") {
      const W = weights[layer.id];
      if (!W || !P || W.cols !== P.length) return null; // not in step yet: skip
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
    return data[layer.id] || [];
  }

  // 3-D axes: a layer's vertices come in 3-D data coordinates; they are
  // projected with the matrix M (4x4, rows) of the picture shown, as
  // matplotlib projects a line: (x', y', z', w) = M (x, y, z, 1) -> (x'/w, y'/w),
  // left out (a break) when a perspective M puts it outside the view
  function projected(V, axes) {
    const M = axes && axes.projection;
    if (!M || !V) return V;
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

  let drawQueued = false;
  function requestDraw() {
    // changes from the kernel: drawn once in the next frame, however many came
    if (drawQueued) return;
    drawQueued = true;
    requestAnimationFrame(() => { drawQueued = false; draw(); });
  }

  function draw() {
    const began = performance.now();
    octx.setTransform(1, 0, 0, 1, 0, 0);
    octx.clearRect(0, 0, over.width, over.height);
    stats.draws += 1;
    stats.lastDraw = began;
    if (!meta) return;
    const ppp = meta.pixels_per_point;
    for (const layer of layers) {
      if (!visible[layer.id]) continue;
      const axes = meta.axes[layer.axes];
      if (!axes || !axes.transform) continue;
      const V = projected(vertices(layer), axes);
      if (!V || !V.length) continue;
      const [a, b, c, d, e, f] = axes.transform;
      const px = V.map(([x, y]) => [a * x + c * y + e, b * x + d * y + f]);
      const style = layer.style;
      octx.save();
      if (style.clip) {
        const [x0, y0, w, h] = axes.clip;
        octx.beginPath();
        octx.rect(x0, y0, w, h);
        octx.clip();
      }
      const paint = PAINTERS[style.type];
      if (paint) { paint(octx, style, px, ppp); octx.restore(); continue; }
      octx.lineWidth = style.width * ppp;
      octx.lineCap = style.cap;
      octx.lineJoin = style.join;
      octx.setLineDash(style.dashes ? style.dashes.map((v) => v * ppp) : []);
      octx.lineDashOffset = (style.dash_offset || 0) * ppp;
      octx.beginPath();
      let open = false;
      for (const [x, y] of px) {
        if (!Number.isFinite(x) || !Number.isFinite(y)) { open = false; continue; }
        if (open) octx.lineTo(x, y); else { octx.moveTo(x, y); open = true; }
      }
      if (style.type === "polygon") {
        octx.closePath();
        if (style.face) { octx.fillStyle = rgba(style.face); octx.fill(); }
      }
      if (style.color && style.width > 0) { octx.strokeStyle = rgba(style.color); octx.stroke(); }
      if (style.marker) drawMarkers(layer, style.marker, px, ppp);
      octx.restore();
    }
    stats.draw_ms += performance.now() - began;
  }

  function drawMarkers(layer, marker, px, ppp) {
    let cached = markers.get(layer.id);
    if (!cached || cached[0] !== ppp) {
      cached = [ppp, markerPath(marker, ppp)];
      markers.set(layer.id, cached);
    }
    const path = cached[1];
    octx.setLineDash([]);
    octx.lineWidth = marker.edge_width * ppp;
    octx.lineJoin = marker.join;
    octx.lineCap = marker.cap;
    const face = rgba(marker.face);
    const edge = rgba(marker.edge);
    const clip = octx.getTransform();
    for (const [x, y] of px) {
      if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
      octx.setTransform(clip.a, clip.b, clip.c, clip.d, x, y);
      if (face) { octx.fillStyle = face; octx.fill(path); }
      if (edge && marker.edge_width > 0) { octx.strokeStyle = edge; octx.stroke(path); }
    }
    octx.setTransform(clip);
  }

  // -- messages to the kernel ----------------------------------------------------
  function send(message, paced = true) {
    if (!paced) { model.send(message); return; }
    const last = out.queue[out.queue.length - 1];
    if (message.type === "move" && last && last.type === "move" &&
        last.target === message.target && last.index === message.index) {
      out.queue[out.queue.length - 1] = message; // the newest wins
    } else if (message.type === "mouse" && message.event === "move" && last &&
               last.type === "mouse" && last.event === "move") {
      out.queue[out.queue.length - 1] = message;
    } else if (message.type === "control" && out.queue.some((m) => m.type === "control" &&
                                                                   m.name === message.name)) {
      const i = out.queue.findIndex((m) => m.type === "control" && m.name === message.name);
      out.queue[i] = message; // the newest value, where the first unsent one was
    } else {
      out.queue.push(message);
    }
    pump();
  }

  function pump() {
    const now = performance.now();
    if (out.inFlight > 0 && now - out.sentAt > LOST_AFTER_MS) out.inFlight = 0;
    while (out.queue.length && out.inFlight < IN_FLIGHT) {
      const message = out.queue[0];
      if (message.type === "move") {
        const interval = moveInterval(message.target);
        if (interval === null) { out.queue.shift(); continue; } // the release carries it
        const wait = out.lastMove + interval - now;
        if (wait > 0) {
          if (!out.timer) out.timer = setTimeout(() => { out.timer = null; pump(); }, wait);
          return;
        }
        out.lastMove = now;
      }
      out.queue.shift();
      message.seq = ++out.seq;
      if (message.type !== "view") out.pointSeq = message.seq;
      model.send(message);
      out.inFlight += 1;
      out.sentAt = now;
      stats.sent += 1;
    }
  }

  function moveInterval(target) {
    const info = (scene.targets || []).find((t) => t.name === target);
    if (info && !info.local) return 0;
    return scene.move_interval_ms === undefined ? 0 : scene.move_interval_ms;
  }

  let lastView = "";
  function reportView() {
    const dpr = window.devicePixelRatio || 1;
    const natural = scene.width || 0;
    const room = el.parentElement ? el.parentElement.clientWidth : 0;
    const fit = natural && room && room < natural ? room / natural : 1;
    const view = `${dpr} ${fit}`;
    if (view === lastView) return; // a resize that changes nothing
    lastView = view;
    send({ type: "view", dpr, fit }, false);
  }

  // -- where the pointer is --------------------------------------------------------
  function devicePoint(event) {
    const box = over.getBoundingClientRect();
    return [(event.clientX - box.left) * over.width / box.width,
            (event.clientY - box.top) * over.height / box.height,
            event.clientX - box.left, event.clientY - box.top];
  }

  function axesAt(x, y) {
    if (!meta) return -1;
    return meta.axes.findIndex((ax) => ax.clip[0] <= x && x <= ax.clip[0] + ax.clip[2] &&
                                       ax.clip[1] <= y && y <= ax.clip[1] + ax.clip[3]);
  }

  function toData(axes, x, y, clamp) {
    const T = meta.axes[axes].transform;
    const [a, b, c, d, e, f] = T;
    const det = a * d - b * c;
    let u = (d * (x - e) - c * (y - f)) / det;
    let v = (-b * (x - e) + a * (y - f)) / det;
    const lim = meta.axes[axes].limits;
    if (clamp && lim) {
      u = Math.min(Math.max(u, Math.min(lim[0], lim[1])), Math.max(lim[0], lim[1]));
      v = Math.min(Math.max(v, Math.min(lim[2], lim[3])), Math.max(lim[2], lim[3]));
    }
    return [u, v];
  }

  function pick(x, y, touch) {
    if (!meta) return null;
    const radius = (scene.pick_radius || 10) * meta.pixels_per_point * (touch ? 2 : 1);
    let best = null;
    for (const target of scene.targets || []) {
      const ax = meta.axes[target.axes];
      const P = points[target.name];
      if (!ax || !ax.transform || !P) continue;
      const [x0, y0, w, h] = ax.clip;
      if (x < x0 || x > x0 + w || y < y0 || y > y0 + h) continue;
      const [a, b, c, d, e, f] = ax.transform;
      P.forEach(([u, v], index) => {
        const distance = Math.hypot(a * u + c * v + e - x, b * u + d * v + f - y);
        if (distance <= radius && (!best || distance < best.distance)) {
          best = { target: target.name, axes: target.axes, index, distance };
        }
      });
    }
    return best;
  }

  function moveLocal(target, index, xy) {
    const info = (scene.targets || []).find((t) => t.name === target);
    if (info && info.local && points[target]) {
      points[target][index] = xy;
      draw();
    }
  }

  function figurePoint(x, y) {
    // device px -> figure px at 100 dpi, origin bottom left (matplotlib's)
    const s = meta ? meta.scale : 1;
    return [x / s, (meta ? meta.height / s : 0) - y / s];
  }

  // -- pointer: mouse, touch, pen -----------------------------------------------------
  function onDown(event) {
    if (event.pointerType === "mouse" && event.button !== 0) return;
    if (!meta) return;
    const [x, y, cx, cy] = devicePoint(event);
    const now = performance.now();
    const double = lastDown && now - lastDown.time < DOUBLE_MS &&
                   Math.hypot(cx - lastDown.x, cy - lastDown.y) < DOUBLE_CSS_PX;
    lastDown = double ? null : { time: now, x: cx, y: cy };
    const hit = pick(x, y, event.pointerType === "touch");
    event.preventDefault();
    over.focus({ preventScroll: true });
    if (double) {
      const target = hit ? hit.target : addTarget(x, y);
      if (hit) send({ type: "remove", target: hit.target, index: hit.index });
      else if (target) send({ type: "add", target: target.name,
                              xy: toData(target.axes, x, y, true) });
      return;
    }
    if (hit) {
      drag = { target: hit.target, axes: hit.axes, index: hit.index,
               pointerId: event.pointerId, moved: false };
      selected[hit.target] = hit.index;
      focusTarget = hit.target;
      capture(event.pointerId);
      send({ type: "press", target: hit.target, index: hit.index });
      draw();
    } else if (scene.forward_mouse) {
      const [fx, fy] = figurePoint(x, y);
      drag = { mouse: true, pointerId: event.pointerId };
      capture(event.pointerId);
      send({ type: "mouse", event: "press", x: fx, y: fy, button: 1 });
    }
  }

  function capture(pointerId) {
    // the drag goes on when the pointer leaves the figure; an event made up
    // by a script has no pointer to capture
    try { over.setPointerCapture(pointerId); } catch (error) { /* not capturable */ }
  }

  function addTarget(x, y) {
    const axes = axesAt(x, y);
    return (scene.targets || []).find((t) => t.addable && t.axes === axes) || null;
  }

  function onMove(event) {
    if (!drag || event.pointerId !== drag.pointerId) return;
    const [x, y] = devicePoint(event);
    if (drag.mouse) {
      const [fx, fy] = figurePoint(x, y);
      send({ type: "mouse", event: "move", x: fx, y: fy, button: 1 });
      return;
    }
    const xy = toData(drag.axes, x, y, true);
    drag.moved = true;
    moveLocal(drag.target, drag.index, xy);
    send({ type: "move", target: drag.target, index: drag.index, xy });
  }

  function onUp(event) {
    if (!drag || event.pointerId !== drag.pointerId) return;
    const [x, y] = devicePoint(event);
    const finished = drag;
    drag = null;
    if (over.hasPointerCapture(event.pointerId)) over.releasePointerCapture(event.pointerId);
    if (finished.mouse) {
      const [fx, fy] = figurePoint(x, y);
      send({ type: "mouse", event: "release", x: fx, y: fy, button: 1 });
      return;
    }
    let xy;
    if (event.type === "pointercancel" || !finished.moved) {
      xy = points[finished.target][finished.index];
    } else {
      xy = toData(finished.axes, x, y, true);
      moveLocal(finished.target, finished.index, xy);
    }
    send({ type: "release", target: finished.target, index: finished.index, xy });
  }

  // -- keyboard ------------------------------------------------------------------------
  function keyTarget() {
    const targets = scene.targets || [];
    return targets.find((t) => t.name === focusTarget) || targets[0] || null;
  }

  function onFocus() {
    const target = keyTarget();
    if (target && selected[target.name] === undefined) selected[target.name] = 0;
    if (target) focusTarget = target.name;
    draw();
  }

  let keyMoving = null;

  function onKey(event) {
    const target = keyTarget();
    if (!target || !points[target.name]) return;
    if (event.key !== "Tab") event.stopPropagation();
    const name = target.name;
    const P = points[name];
    let index = Math.min(selected[name] || 0, P.length - 1);
    const steps = { ArrowLeft: [-1, 0], ArrowRight: [1, 0], ArrowUp: [0, 1], ArrowDown: [0, -1] };
    if (event.key === "Tab") {
      const next = index + (event.shiftKey ? -1 : 1);
      if (next < 0 || next >= P.length) return; // leave the figure
      event.preventDefault();
      selected[name] = next;
      send({ type: "press", target: name, index: next });
      draw();
    } else if (event.key in steps) {
      event.preventDefault();
      const [dx, dy] = steps[event.key];
      const step = (scene.key_step || [0.1, 0.1]).map((v) => v * (event.shiftKey ? 10 : 1));
      const xy = [P[index][0] + dx * step[0], P[index][1] + dy * step[1]];
      const lim = meta && meta.axes[target.axes] && meta.axes[target.axes].limits;
      if (lim) {
        xy[0] = Math.min(Math.max(xy[0], Math.min(lim[0], lim[1])), Math.max(lim[0], lim[1]));
        xy[1] = Math.min(Math.max(xy[1], Math.min(lim[2], lim[3])), Math.max(lim[2], lim[3]));
      }
      keyMoving = { target: name, index, xy };
      if (target.local) moveLocal(name, index, xy); else P[index] = xy;
      send({ type: "move", target: name, index, xy });
    } else if (event.key === "Delete" || event.key === "Backspace" || event.key === "-") {
      event.preventDefault();
      send({ type: "remove", target: name, index });
    } else if (event.key === "Insert" || event.key === "+" || event.key === "=") {
      event.preventDefault();
      const a = P[index];
      const b = index + 1 < P.length ? P[index + 1] : null;
      const before = index > 0 ? P[index - 1] : null;
      const xy = b ? [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2]
        : before ? [a[0] + (a[0] - before[0]) / 2, a[1] + (a[1] - before[1]) / 2] : a.slice();
      send({ type: "add", target: name, xy, after: index });
    } else if (event.key === "Escape") {
      over.blur();
    }
  }

  function onKeyUp(event) {
    if (keyMoving && event.key.startsWith("Arrow")) {
      const { target, index, xy } = keyMoving;
      keyMoving = null;
      send({ type: "release", target, index, xy });
    }
  }

  // -- the widget's sliders ------------------------------------------------------------
  // An ipywidgets slider sends its next change only after the kernel has
  // answered the last one; the page hears the slider's model itself and
  // passes its changes on, two at a time (where the frontend lets a widget
  // find another one's model).
  const watched = [];
  let closed = false;
  async function watchControls() {
    const manager = model.widget_manager;
    if (!manager || typeof manager.get_model !== "function") return;
    for (const [name, id] of Object.entries(model.get("controls") || {})) {
      let other;
      try { other = await manager.get_model(id); } catch (error) { continue; }
      if (closed) return;
      if (!other || typeof other.on !== "function") continue;
      const handler = () => {
        // a value the kernel set is no move (ipywidgets applies kernel state
        // under _state_lock)
        const lock = other._state_lock;
        if (lock && Object.prototype.hasOwnProperty.call(lock, "value")) return;
        send({ type: "control", name, value: other.get("value") });
      };
      other.on("change:value", handler);
      watched.push([other, handler]);
    }
  }

  // -- wiring ------------------------------------------------------------------------
  const listeners = [
    [over, "pointerdown", onDown], [over, "pointermove", onMove],
    [over, "pointerup", onUp], [over, "pointercancel", onUp],
    [over, "keydown", onKey], [over, "keyup", onKeyUp], [over, "focus", onFocus],
    [over, "contextmenu", (event) => { if (drag) event.preventDefault(); }],
  ];
  for (const [node, type, handler] of listeners) node.addEventListener(type, handler);

  function onCustom(message) {
    if (message && message.type === "ack") {
      out.inFlight = Math.max(0, out.inFlight - 1);
      stats.acks += 1;
      pump();
    }
  }
  const onScene = () => { takeScene(); requestDraw(); };
  const onWeights = () => { takeWeights(); requestDraw(); };
  const onUpdate = () => { takeUpdate(); requestDraw(); };
  const events = [
    ["msg:custom", onCustom], ["change:scene", onScene], ["change:weights", onWeights],
    ["change:weights_index", onWeights], ["change:update", onUpdate],
    ["change:image", takeImage], ["change:image_meta", takeImage],
  ];
  for (const [name, handler] of events) model.on(name, handler);

  let resizeTimer = null;
  const resized = new ResizeObserver(() => {
    clearTimeout(resizeTimer);
    resizeTimer = setTimeout(reportView, 150);
  });
  if (el.parentElement) resized.observe(el.parentElement);
  let ratio = null;
  function watchRatio() {
    ratio = window.matchMedia(`(resolution: ${window.devicePixelRatio || 1}dppx)`);
    ratio.addEventListener("change", onRatio, { once: true });
  }
  function onRatio() { reportView(); watchRatio(); }
  watchRatio();

  takeScene();
  takeWeights();
  takeUpdate();
  takeImage();
  reportView();
  watchControls();

  // for tests and for the curious: what the page shows, as data
  root.__splinekit = {
    stats,
    snapshot() {
      return {
        image_version: shownVersion,
        update_seq: updateSeq,
        dragging: !!drag,
        unsent: out.queue.length,
        in_flight: out.inFlight,
        points: JSON.parse(JSON.stringify(points)),
        selected: Object.fromEntries(Object.entries(selected)
          .filter(([name]) => kernelSelects.has(name))),
        layers: layers.map((layer) => {
          const V = projected(vertices(layer), meta && meta.axes[layer.axes]);
          return { id: layer.id, source: layer.source, visible: !!visible[layer.id],
                   style: layer.style,
                   vertices: V ? V.map(([x, y]) => [Number.isFinite(x) ? x : null,
                                                    Number.isFinite(y) ? y : null]) : null };
        }),
      };
    },
  };

  return () => {
    for (const [node, type, handler] of listeners) node.removeEventListener(type, handler);
    for (const [name, handler] of events) model.off(name, handler);
    closed = true;
    for (const [other, handler] of watched) other.off("change:value", handler);
    resized.disconnect();
    if (ratio) ratio.removeEventListener("change", onRatio);
    clearTimeout(resizeTimer);
    if (out.timer) clearTimeout(out.timer);
  };
}

export default { render };
