"""A live figure saved for a page without a kernel: its state and what it shows
at every stop of its controls.

:func:`saved_state` reads the figure's page widget (its synced traits, the
same the page gets from a kernel) and, with ``tables=True``, moves every
control through the path the page takes (a page-set ``values``, as when a
control is let go), one at a time from the saved values, and writes down
what the page would then get: each entry a *patch*, the traits that differ
from the saved state. ``static_model.js`` serves the page module from it.

The saved state (JSON):

``{trait: value, ...}``
    Every synced trait of the page widget but ipywidgets' own (``_model_*``,
    ``_view_*``, ``layout``, ...) and the module itself (``_esm``); bytes
    as base64, their keys listed in ``"_bytes"``.
``"tables"``
    ``images``: pictures (base64 PNG at device pixel ratio 1), pooled by
    content; ``matrices``: the ``W`` of single layers (base64 float64),
    pooled by content; ``entries``: ``[{"set": {name: value}, "patch":
    {...}}]``, the values set (one control, or two: a menu and a slider it
    changes) and what the page gets then; ``stops``: per control the values
    the entries hold; ``steps``: per slider the step of its stops where it
    is coarser than the slider's own; ``follows``: what depends on the
    draggable points besides the page's own layers (``controls``: the
    controls whose values change when a point moves; ``background``: a
    static artist, such as a readout in the picture, that changes);
    ``coordinates``: sliders that show and move a coordinate of the selected
    point (``{name: {"target", "axis"}}``: the page moves the point itself);
    ``picks``: per target, the patch a press on each point gives (its
    selection).

A patch holds ``image`` as an index into ``images`` (its ``image_meta``
without ``version``), ``weights`` as ``{layer: index into matrices}``
beside ``weights_index`` (without ``version``), ``update`` and ``values``
as the keys that differ (merged over the saved ones), ``update`` without
``seq``; every other trait as it is.

Everything is computed by the kernel as after the move itself, and the
figure is put back exactly as it was (checked: a figure that does not come
back raises :class:`RuntimeError`).
"""

from __future__ import annotations

import base64
import contextlib
import dataclasses
import hashlib
import itertools
import json
import math
import zlib
from collections.abc import Iterable, Iterator
from typing import Any

import numpy as np

__all__ = ["BUDGET", "MAX_STOPS", "pack_tables", "saved_state", "table_size"]

#: At most this many stops per slider (a coarser step beyond it).
MAX_STOPS = 101
#: The tables of one figure, compressed (zlib, as a page's gzip), at most
#: this many bytes: products of pairs are left out, and then sliders made
#: coarser, until they fit.
BUDGET = 200_000
#: Products of a menu and a slider get at most this many stops of the slider.
PAIR_STOPS = (11, 26, 51)
#: Menus with more options than this get no products.
PAIR_OPTIONS = 16
#: Multiple choices with at most this many options: every subset.
SUBSETS_UP_TO = 6

#: Traits that are ipywidgets' own or not the figure's state.
_SKIPPED = {"layout", "tabbable", "tooltip", "_dom_classes", "_esm", "_anywidget_id"}
#: Dict traits patched key by key.
_MERGED = ("values", "update")
#: Keys that count up with every publish (the static model counts its own).
_COUNTERS = {"image_meta": "version", "weights_index": "version", "update": "seq"}


def _synced(page: Any) -> list[str]:
    return sorted(name for name in page.traits(sync=True)
                  if name not in _SKIPPED and not name.startswith(("_model_", "_view_")))


class _NotPlain(Exception):
    """A value that only a JSON round trip makes plain."""


def _plain(value: Any) -> Any:
    """A trait value as JSON has it (tuples as lists, numpy scalars as numbers):
    a copy made of dicts with string keys, lists, strings, numbers, booleans
    and None as they are, else what a JSON round trip gives."""
    try:
        return _walk(value)
    except _NotPlain:
        return json.loads(json.dumps(value, default=_json_default))


#: The types JSON keeps as they are.
_SCALARS = frozenset({str, int, float, bool, type(None)})


def _walk(value: Any) -> Any:
    kind = type(value)
    if kind is list or kind is tuple:
        return [item if type(item) in _SCALARS else _walk(item) for item in value]
    if kind is dict:
        out = {}
        for key, item in value.items():
            if type(key) is not str:
                raise _NotPlain
            out[key] = item if type(item) in _SCALARS else _walk(item)
        return out
    if kind in _SCALARS:
        return value
    raise _NotPlain


def _equal(value: Any, plain: Any) -> bool:
    """Whether a trait value equals a plain one (then it is that one as
    JSON has it: equal numbers, lists for tuples)."""
    try:
        return bool(value == plain)
    except (TypeError, ValueError):  # an array inside: not plain
        return False


def _json_default(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (set, frozenset)):
        return sorted(value)
    raise TypeError(f"not JSON: {type(value).__name__}")


def _page_of(figure: Any) -> Any:
    page = getattr(figure, "page", None)
    if page is None or not hasattr(page, "traits"):
        if hasattr(figure, "traits") and hasattr(figure, "_receive"):
            return figure  # the page widget itself
        raise TypeError(f"figure must be a live figure or its page widget, "
                        f"got {type(figure).__name__}")
    return page


def _fingerprint(value: Any) -> Any:
    """``value`` (a figure's state entry) as something hashable that is equal
    exactly when the value is: arrays by dtype, shape and bytes; anything
    else unknown by its type and ``repr`` (at worst never equal: a picture
    rendered again)."""
    if isinstance(value, np.ndarray):
        return ("ndarray", value.dtype.str, value.shape, value.tobytes())
    if isinstance(value, dict):
        return ("dict", tuple(sorted(((repr(k), _fingerprint(v)) for k, v in value.items()),
                                     key=lambda item: item[0])))
    if isinstance(value, (list, tuple)):
        return (type(value).__name__, tuple(_fingerprint(v) for v in value))
    if isinstance(value, (set, frozenset)):
        return (type(value).__name__, tuple(sorted(repr(v) for v in value)))
    return (type(value).__name__, repr(value))


@contextlib.contextmanager
def _pictures_by_state(page: Any) -> Iterator[None]:
    """While the tables are made: a background already rendered for the same
    figure state, selection and view is not rendered again.

    A background is what ``_show`` draws from the state (``_compute`` is
    pure) in the view of :meth:`.background.Painter.key`; the painter's key
    also counts every change of a static artist, so a control that goes
    back and forth (a menu, a readout shown and hidden) would render the
    same picture again each time. The picture is the one rendered then;
    its key is the painter's key now (what the figure compares)."""
    owner = getattr(page, "_owner", None)
    painter = getattr(owner, "painter", None)
    if painter is None or not hasattr(owner, "_state") or "render" in vars(painter):
        yield
        return
    render, rendered = painter.render, {}

    def render_once(scale: float) -> Any:
        selected = tuple((name, owner._selected(name)) for name, _ax, _p in owner._targets())
        seen = (painter.view_key(scale), _fingerprint(owner._state), _fingerprint(selected),
                getattr(owner, "language", None))
        picture = rendered.get(seen)
        if picture is None:
            picture = rendered[seen] = render(scale)
        return dataclasses.replace(picture, key=painter.key(scale))

    painter.render = render_once
    try:
        yield
    finally:
        del painter.render


class _Driver:
    """The page's side of one figure, in Python: messages and page-set traits
    as the page sends them, snapshots of what it gets back."""

    def __init__(self, page: Any, view: bool = True):
        self.page = page
        self.seq = 0
        self._names = _synced(page)
        self._last: dict[str, tuple] = {}
        #: the saved state's snapshot, once taken
        self.saved: dict[str, Any] = {}
        if view:  # a page of its own, at device pixel ratio 1 (else the one it has)
            self.message({"type": "view", "dpr": 1.0, "fit": 1.0})
        self.ack_pictures()

    def message(self, content: dict) -> None:
        self.seq += 1
        self.page._receive(self.page, {**content, "seq": self.seq})
        self.settle()

    def settle(self) -> None:
        """What the kernel's loop would do next: the controls that follow a
        moving slider at most ten times a second follow now."""
        sync = getattr(getattr(self.page, "_owner", None), "_sync", None)
        if sync is not None and getattr(sync, "_later", None) is not None:
            sync.sync()

    def ack_pictures(self) -> None:
        meta = self.page.image_meta or {}
        for _ in range(3):  # whatever is in flight: shown
            self.page._receive(self.page, {"type": "image-ack", "version": meta.get("version")})

    def set_values(self, values: dict) -> None:
        """The page sets ``values`` (a control let go)."""
        self.page.set_state({"values": values})
        self.settle()
        self.ack_pictures()

    def snapshot(self) -> dict:
        """The synced traits as JSON has them (bytes as they are): a trait
        not set again since the last snapshot is not converted again, one
        equal to the saved state is the saved state's value (what differs
        from it is all a patch holds)."""
        page, last, saved, out = self.page, self._last, self.saved, {}
        for name in self._names:
            value = getattr(page, name)
            seen = last.get(name)
            if seen is None or seen[0] is not value:
                if name in saved and _equal(value, saved[name]):
                    seen = (value, saved[name])
                else:
                    seen = (value, bytes(value) if isinstance(value, bytes) else _plain(value))
                last[name] = seen
            out[name] = seen[1]
        return out


def _matrices(snapshot: dict) -> dict[str, bytes]:
    """The ``W`` of each layer, as bytes, from ``weights`` and ``weights_index``."""
    data = snapshot.get("weights", b"")
    out = {}
    for layer, (offset, rows, cols) in (snapshot.get("weights_index") or {}).get(
            "layers", {}).items():
        out[layer] = data[8 * offset: 8 * (offset + rows * cols)]
    return out


def _without(value: Any, key: str) -> Any:
    if isinstance(value, dict):
        return {k: v for k, v in value.items() if k != key}
    return value


class _Tables:
    """Pools and entries, as the state's ``tables``."""

    def __init__(self, base: dict):
        self.base = base
        self.base_matrices = _matrices(base)
        self.images: list[str] = []
        self.matrices: list[str] = []
        self._image_ids: dict[str, int] = {}
        self._matrix_ids: dict[str, int] = {}
        self.entries: list[dict] = []
        self.stops: dict[str, list] = {}
        self.steps: dict[str, float] = {}
        self.follows: dict[str, Any] = {"controls": [], "background": False}
        self.coordinates: dict[str, dict] = {}
        self.picks: dict[str, list] = {}
        self.pair_steps: dict[str, float] = {}
        # what size() keeps between calls
        self._entry_texts: dict[int, tuple[dict, tuple, list[str]]] = {}
        self._images_json: tuple[list | None, str] = (None, "")
        self._matrix_counts: dict[str, int] = {}
        self._stream: tuple[list, Any, int] = ([], zlib.compressobj(6), 0)
        self._json_stream: tuple[str | None, list[str], Any, int] = (None, [], None, 0)

    def _pool(self, pool: list, ids: dict, data: bytes) -> int:
        key = hashlib.sha256(data).hexdigest()
        if key not in ids:
            ids[key] = len(pool)
            pool.append(base64.b64encode(data).decode("ascii"))
        return ids[key]

    def patch(self, snapshot: dict) -> dict:
        """What differs in ``snapshot`` from the saved state (pictures and
        matrices as indices into the pools)."""
        return self.pooled(self.difference(snapshot))

    def pooled(self, difference: dict) -> dict:
        """A :meth:`difference` with its picture and matrices pooled."""
        patch = {}
        for name, value in difference.items():
            if name == "image":
                value = self._pool(self.images, self._image_ids, value)
            elif name == "weights":
                value = {layer: self._pool(self.matrices, self._matrix_ids, data)
                         for layer, data in value.items()}
            patch[name] = value
        return patch

    def difference(self, snapshot: dict) -> dict:
        """What differs in ``snapshot`` from the saved state, the picture and
        the matrices as bytes."""
        base, patch = self.base, {}
        for name, value in snapshot.items():
            if name in ("weights", "image"):
                continue
            if name == "weights_index":
                matrices = _matrices(snapshot)
                index = _without(value, "version")
                if matrices != self.base_matrices or index != _without(base[name], "version"):
                    patch["weights_index"] = index
                    patch["weights"] = matrices
            elif name == "image_meta":
                meta = _without(value, "version")
                if snapshot["image"] != base["image"] or meta != _without(base[name], "version"):
                    patch["image"] = snapshot["image"]
                    patch["image_meta"] = meta
            elif name in _MERGED and isinstance(value, dict) and set(value) == set(base[name]):
                counter = _COUNTERS.get(name)
                changed = {k: v for k, v in value.items()
                           if k != counter and v != base[name][k]}
                if changed:
                    patch[name] = changed
            elif isinstance(value, bytes):
                if value != base[name]:
                    patch[name] = {"base64": base64.b64encode(value).decode("ascii")}
            elif value != base[name]:
                patch[name] = {"full": value} if name in _MERGED else value
        return patch

    def prune(self) -> None:
        """Drop pooled pictures and matrices no entry uses, renumbered."""
        used_images = sorted({e["patch"]["image"] for e in self.entries if "image" in e["patch"]}
                             | {p["image"] for ps in self.picks.values() for p in ps
                                if "image" in p})
        used = sorted({i for e in self.entries for i in e["patch"].get("weights", {}).values()}
                      | {i for ps in self.picks.values() for p in ps
                         for i in p.get("weights", {}).values()})
        image_map = {old: new for new, old in enumerate(used_images)}
        matrix_map = {old: new for new, old in enumerate(used)}
        for patch in [e["patch"] for e in self.entries] + [
                p for ps in self.picks.values() for p in ps]:
            if "image" in patch:
                patch["image"] = image_map[patch["image"]]
            if "weights" in patch:
                patch["weights"] = {k: matrix_map[v] for k, v in patch["weights"].items()}
        self.images = [self.images[i] for i in used_images]
        self.matrices = [self.matrices[i] for i in used]
        self._image_ids = {k: image_map[v] for k, v in self._image_ids.items() if v in image_map}
        self._matrix_ids = {k: matrix_map[v] for k, v in self._matrix_ids.items()
                            if v in matrix_map}

    def size(self) -> int:
        """:func:`table_size` of :meth:`as_dict`, from parts kept between
        calls: each entry's JSON, the pictures' JSON, and both compressed
        streams (zlib's output does not depend on how its input is cut) as
        far as they are unchanged: the tables' JSON up to its last entry
        while the pools stay as they are and entries are only added, the
        matrices' buffer while the pool only grows."""
        tables = self.as_dict()
        head, tail = [], []
        for key, value in tables.items():
            if key == "entries":
                head.append(("," if head else "") + _json(key) + ":[")
                tail = ["]"]
                continue
            if key == "images":
                if self._images_json[0] != value:
                    self._images_json = (list(value), _json(value))
                text = self._images_json[1]
            elif key == "matrices":
                text = _json(self._offsets())
            else:
                text = _json(value)
            (tail if tail else head).append(("," if tail or len(head) else "") + _json(key) + ":"
                                            + text)
        head_text = "{" + "".join(head)
        tail_text = "".join(tail) + "}"
        texts = [self._entry_json(entry) for entry in self.entries]
        fed_head, fed, stream, length = self._json_stream
        if fed_head != head_text or len(fed) > len(texts) or any(
                a != b for a, b in zip(fed, texts, strict=False)):
            fed, stream = [], zlib.compressobj(6)
            fed_head, length = head_text, len(stream.compress(head_text.encode()))
        for text in texts[len(fed):]:
            length += len(stream.compress((("," if fed else "") + text).encode()))
            fed.append(text)
        self._json_stream = (fed_head, fed, stream, length)
        rest = stream.copy()
        compressed = length + len(rest.compress(tail_text.encode())) + len(rest.flush())
        return _b64_length(compressed) + _b64_length(self._matrices_z())

    def _entry_json(self, entry: dict) -> str:
        """``_json(entry)``: its text kept but for the pool indices of its
        patch, which :meth:`prune` renumbers."""
        patch = entry.get("patch")
        if list(entry) != ["set", "patch"] or not isinstance(patch, dict):
            return _json(entry)
        seen = self._entry_texts.get(id(entry))
        if seen is None or seen[0] is not entry or seen[1] != tuple(patch):
            pieces, text = [], '{"set":' + _json(entry["set"]) + ',"patch":{'
            for number, (key, value) in enumerate(patch.items()):
                text += ("," if number else "") + _json(key) + ":"
                if key in ("image", "weights"):
                    pieces.append(text)
                    text = ""
                else:
                    text += _json(value)
            pieces.append(text + "}}")
            seen = self._entry_texts[id(entry)] = (entry, tuple(patch), pieces)
        pieces, filled = seen[2], []
        indices = iter(_json(patch[key]) for key in patch if key in ("image", "weights"))
        for piece in pieces[:-1]:
            filled.append(piece)
            filled.append(next(indices))
        filled.append(pieces[-1])
        return "".join(filled)

    def _offsets(self) -> list[list[int]]:
        offsets, offset = [], 0
        for text in self.matrices:
            count = self._matrix_counts.get(text)
            if count is None:
                count = self._matrix_counts[text] = len(base64.b64decode(text)) // 8
            offsets.append([offset, count])
            offset += count
        return offsets

    def _matrices_z(self) -> int:
        """Bytes of the pooled matrices' buffer compressed (zlib, level 6)."""
        fed, stream, length = self._stream
        if len(fed) > len(self.matrices) or any(
                a is not b for a, b in zip(fed, self.matrices, strict=False)):
            fed, stream, length = [], zlib.compressobj(6), 0
        for text in self.matrices[len(fed):]:
            length += len(stream.compress(base64.b64decode(text)))
            fed.append(text)
        self._stream = (fed, stream, length)
        return length + len(stream.copy().flush())

    def as_dict(self) -> dict:
        return {"images": self.images, "matrices": self.matrices, "entries": self.entries,
                "stops": self.stops, "steps": self.steps, "follows": self.follows,
                "coordinates": self.coordinates, "picks": self.picks,
                "pair_steps": self.pair_steps}


def _grid(low: float, high: float, step: float, most: int) -> tuple[list[float], float]:
    """Stops from ``low`` to ``high`` by ``step`` (a multiple of it when that
    would be more than ``most``), and the step taken."""
    if not (step > 0 and high > low):
        return [low], step
    count = int(math.floor((high - low) / step + 1e-9)) + 1
    stride = max(1, math.ceil((count - 1) / max(1, most - 1)))
    decimals = max(0, -math.floor(math.log10(step)) + 3)
    stops = [round(low + k * step, decimals) for k in range(0, count, stride)]
    if stops[-1] < high - 1e-9 * max(1.0, abs(high)):
        stops.append(round(high, decimals))
    return stops, stride * step


def _stops(spec: dict, most: int = MAX_STOPS) -> tuple[list, float | None]:
    """The values a control's table holds, and for a slider the step between them."""
    kind = spec.get("kind")
    if kind in ("slider", "int-slider"):
        low, high = float(spec["min"]), float(spec["max"])
        step = float(spec.get("step") or (1 if kind == "int-slider" else (high - low) / 100))
        if kind == "int-slider":
            step = max(1.0, round(step))
        stops, taken = _grid(low, high, step, most)
        if kind == "int-slider":
            stops = sorted({int(round(s)) for s in stops})
        return stops, (taken if taken > step * (1 + 1e-9) else None)
    if kind in ("menu", "toggle"):
        return list(range(len(spec.get("options", [])))), None
    if kind == "multi":
        count = len(spec.get("options", []))
        if count <= SUBSETS_UP_TO:
            subsets = itertools.chain.from_iterable(
                itertools.combinations(range(count), k) for k in range(count + 1))
            return [list(s) for s in subsets], None
        return [[i] for i in range(count)], None  # one option alone (see _multi_near)
    if kind == "checkbox":
        return [False, True], None
    return [], None


def _multi_near(saved: list, stops: list) -> list:
    """Many options: each one toggled alone from the saved choice."""
    out = []
    for (i,) in stops:
        out.append(sorted(set(saved) ^ {i}))
    return out


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, float) or isinstance(b, float):
        try:
            return math.isclose(float(a), float(b), rel_tol=1e-12, abs_tol=1e-12)
        except (TypeError, ValueError):
            return False
    return a == b


class _Saver:
    def __init__(self, page: Any, view: bool = True):
        self.driver = _Driver(page, view)
        self.base = self.driver.snapshot()
        self.driver.saved = self.base
        self.values = self.base.get("values", {})
        self.tables = _Tables(self.base)
        #: what the page gets for settings made from the saved state, by the
        #: settings (a control's stop, a menu's option and a slider's stop):
        #: the same whichever way the figure went there, so computed once
        self._reached: dict[str, dict] = {}

    def specs(self, snapshot: dict | None = None) -> dict[str, dict]:
        snapshot = snapshot or self.base
        return {spec["name"]: spec for spec in snapshot.get("controls", [])}

    def movable(self, spec: dict) -> bool:
        return spec.get("kind") != "readout" and not spec.get("disabled")

    def set(self, name: str, value: Any) -> None:
        """The page lets go of control ``name`` at ``value``: a page-set
        ``values`` with that control (the kernel publishes all of them back)."""
        self.driver.set_values({name: value})

    def restore(self, names: Iterable[str] = ()) -> None:
        """Back to the saved values, exactly (checked): the controls
        ``names`` first, in reverse, then any other that still differs."""
        for name in reversed(list(names)):
            self.set(name, self.values[name])
        for _ in range(3):
            patch = self.tables.difference(self.driver.snapshot())
            if not patch:
                return
            if set(patch) == {"message"}:
                self._clear_message()
                continue
            shown = patch.get("values", {})
            specs = self.specs()
            for name in shown:
                if name in specs and specs[name].get("kind") != "readout":
                    self.set(name, self.values[name])
        patch = self.tables.difference(self.driver.snapshot())
        if patch:
            raise RuntimeError("the figure did not come back to its saved state: "
                               f"{sorted(patch)} differ")

    def _clear_message(self) -> None:
        """A refused value leaves its message; the saved state has its own."""
        owner = getattr(self.driver.page, "_owner", None)
        saved = self.base.get("message") or {}
        if owner is not None and hasattr(owner, "_set_message"):
            owner._set_message(saved.get("text", ""), error=bool(saved.get("error")))
        else:
            self.driver.page.message = dict(saved)

    def entry(self, settings: dict) -> dict:
        """Set ``settings`` (in order) as the page does; what the page gets."""
        for name, value in settings.items():
            self.set(name, value)
        return self.tables.patch(self.driver.snapshot())

    def recall(self, settings: dict) -> dict | None:
        """The patch of ``settings`` (made from the saved state) if it was
        reached before, pooled in the tables now; else None."""
        difference = self._reached.get(_settings_key(settings))
        return None if difference is None else self.tables.pooled(difference)

    def reach(self, settings: dict, moves: dict) -> dict:
        """Make ``moves`` (the rest of the way to ``settings``, from where the
        figure is) as the page does; the patch, kept for :meth:`recall`."""
        for name, value in moves.items():
            self.set(name, value)
        difference = self.tables.difference(self.driver.snapshot())
        self._reached[_settings_key(settings)] = difference
        return self.tables.pooled(difference)

    def coordinates(self) -> None:
        """Sliders that show a coordinate of the selected point and move it
        (``{name: {"target", "axis"}}``): the static page moves the point
        itself, as a drag. Found by moving each slider one step."""
        found = {}
        base_points = (self.base.get("update") or {}).get("points", {})
        selected = (self.base.get("update") or {}).get("selected", {})
        for name, spec in self.specs().items():
            if spec.get("kind") != "slider" or not self.movable(spec):
                continue
            value, step = float(self.values[name]), float(spec.get("step") or 0.01)
            to = value + step if value + step <= spec["max"] else value - step
            patch = self.entry({name: to})
            self.restore([name])
            moved = (patch.get("update") or {}).get("points")
            if not moved:
                continue
            for target, points in moved.items():
                before = base_points.get(target, [])
                changed = [(i, k) for i, (p, q) in enumerate(zip(points, before, strict=False))
                           for k in range(len(p)) if p[k] != q[k]]
                if (len(changed) == 1 and changed[0][0] == selected.get(target)
                        and _same(points[changed[0][0]][changed[0][1]], to)):
                    found[name] = {"target": target, "axis": changed[0][1]}
        self.tables.coordinates = found

    def picks(self) -> None:
        """What a press on each point shows (its selection)."""
        picks = {}
        for name, points in (self.base.get("update") or {}).get("points", {}).items():
            picks[name] = []
            for index, xy in enumerate(points):
                self.driver.message({"type": "press", "target": name, "index": index})
                self.driver.message({"type": "release", "target": name, "index": index,
                                     "xy": xy})
                self.driver.ack_pictures()
                picks[name].append(self.tables.patch(self.driver.snapshot()))
                self.restore()
        self.tables.picks = picks

    def star(self, most: int = MAX_STOPS) -> None:
        """Each control moved alone from the saved values."""
        tables = self.tables
        for name, spec in self.specs().items():
            if not self.movable(spec) or name in self.tables.coordinates:
                continue
            stops, step = _stops(spec, most)
            if spec.get("kind") == "multi" and len(spec.get("options", [])) > SUBSETS_UP_TO:
                stops = _multi_near(self.values.get(name, []), stops)
            if not stops:
                continue
            tables.stops[name] = stops
            if step is not None:
                tables.steps[name] = step
            sliding = spec.get("kind") in ("slider", "int-slider")
            moved = False
            for stop in stops:
                if _same(stop, self.values.get(name)):
                    continue
                settings = {name: stop}
                patch = self.recall(settings)
                if patch is None:
                    patch, moved = self.reach(settings, settings), True
                    if not sliding:  # a menu's option from the saved state (a slider's
                        self.restore([name])  # stops follow each other, as a drag)
                tables.entries.append({"set": settings, "patch": patch})
            if moved:
                self.restore([name])

    def pairs(self, budget: int) -> list[str]:
        """Products of a menu and a slider it changes (its range, whether it
        is disabled, or what it shows at a stop), as many and as fine as
        fit in ``budget`` bytes of tables; returns the pairs left out."""
        specs = self.specs()
        menus = [n for n, s in specs.items() if s.get("kind") in ("menu", "toggle")
                 and self.movable(s) and len(s.get("options", [])) <= PAIR_OPTIONS]
        sliders = [n for n, s in specs.items() if s.get("kind") in ("slider", "int-slider")]
        star = {json.dumps(e["set"], sort_keys=True): e["patch"] for e in self.tables.entries}
        wanted = []
        for menu in menus:
            for option in self.tables.stops.get(menu, []):
                if _same(option, self.values.get(menu)):
                    continue
                menu_patch = star[json.dumps({menu: option}, sort_keys=True)]
                changed = self.specs({**self.base, "controls": menu_patch.get(
                    "controls", self.base.get("controls", []))})
                for slider in sliders:
                    spec = changed.get(slider)
                    if spec is None or not self.movable(spec):
                        continue  # it cannot move under this option
                    if spec != specs[slider] or self._differs(menu, option, slider, spec, star):
                        wanted.append((menu, option, slider, spec))
        # every product at the fewest stops first, then finer where it fits
        # (cheapest first): a product's entries replaced by finer ones
        levels = sorted(PAIR_STOPS)
        chosen: dict[tuple, int] = {}
        spent = {}
        start = self.tables.size()
        for menu, option, slider, spec in wanted:
            key = (menu, option, slider)
            self._product(menu, option, slider, spec, levels[0])
            now = self.tables.size()
            spent[key] = now - start
            start = now
            chosen[key] = levels[0]
        left_out = set()
        for menu, option, slider, _ in sorted(wanted, key=lambda w: -spent[w[:3]]):
            if start <= budget:
                break  # the dearest products go first, until the rest fits
            self._drop(menu, option, slider)
            left_out.add(f"{menu} x {slider}")
            start = self.tables.size()
        wanted = [w for w in wanted if f"{w[0]} x {w[2]}" not in left_out]
        order = sorted(wanted, key=lambda w: spent[w[:3]])
        for level in levels[1:]:
            for menu, option, slider, spec in order:
                key = (menu, option, slider)
                if spent[key] * (level / levels[0] - 1) > budget - start:
                    continue
                self._drop(menu, option, slider)
                self._product(menu, option, slider, spec, level)
                now = self.tables.size()
                if now > budget:  # too much after all: back to the coarser one
                    self._drop(menu, option, slider)
                    self._product(menu, option, slider, spec, chosen[key])
                    now = self.tables.size()
                else:
                    chosen[key] = level
                spent[key] += now - start
                start = now
        self.tables.pair_steps = {f"{m}={o} x {s}": _stops(spec, chosen[(m, o, s)])[1]
                                  for m, o, s, spec in wanted
                                  if _stops(spec, chosen[(m, o, s)])[1] is not None}
        return sorted(left_out)

    def _product(self, menu: str, option: Any, slider: str, spec: dict, most: int) -> None:
        moved = False
        for stop in _stops(spec, most)[0]:
            settings = {menu: option, slider: stop}
            patch = self.recall(settings)
            if patch is None:
                if not moved:
                    self.set(menu, option)
                    moved = True
                patch = self.reach(settings, {slider: stop})
            self.tables.entries.append({"set": settings, "patch": patch})
        if moved:
            self.set(slider, self.values[slider])
            self.restore([menu])

    def _drop(self, menu: str, option: Any, slider: str) -> None:
        """Forget a product's entries (and what only they held in the pools)."""
        self.tables.entries = [e for e in self.tables.entries
                               if not (len(e["set"]) == 2 and e["set"].get(menu) == option
                                       and slider in e["set"])]
        self.tables.prune()

    def _differs(self, menu: str, option: int, slider: str, spec: dict, star: dict) -> bool:
        """Whether the slider shows something else under ``menu = option``
        than the menu's and the slider's own patches together."""
        stops, _ = _stops(spec, 5)
        stops = [stop for stop in stops if not _same(stop, self.values.get(slider))]
        for stop in stops[1:2] or stops[:1]:
            alone = star.get(json.dumps({slider: stop}, sort_keys=True))
            if alone is None:
                continue
            settings = {menu: option, slider: stop}
            both = self.recall(settings)
            if both is None:
                both = self.reach(settings, settings)
                self.restore([menu, slider])
            merged = dict(star[json.dumps({menu: option}, sort_keys=True)])
            for key, value in alone.items():
                if key in _MERGED and key in merged and "full" not in value:
                    merged[key] = {**merged[key], **value}
                else:
                    merged[key] = value
            if _plain(merged) != _plain(both):
                return True
        return False

    def follows(self) -> None:
        """What changes, besides the page's own layers, when a point moves:
        one point of each target moved by a key step and back."""
        base, driver = self.base, self.driver
        scene = base.get("scene", {})
        step = scene.get("key_step") or [0.01, 0.01]
        controls, background = set(), False
        for name, points in (base.get("update") or {}).get("points", {}).items():
            if not points:
                continue
            index = len(points) // 2
            xy = points[index]
            moved = [xy[0], xy[1] + float(step[1])] + list(xy[2:])
            seen = []
            for to in (xy, moved, xy):  # picked, moved, back
                driver.message({"type": "press", "target": name, "index": index})
                driver.message({"type": "release", "target": name, "index": index, "xy": to})
                driver.ack_pictures()
                seen.append(self.tables.patch(driver.snapshot()))
            picked, after = seen[0], seen[1]
            for control, value in after.get("values", {}).items():
                if (value != picked.get("values", {}).get(control, self.values.get(control))
                        and control not in self.tables.coordinates):
                    controls.add(control)
            if after.get("image") != picked.get("image"):
                background = True
            self.restore()
        self.tables.follows = {"controls": sorted(controls), "background": background}

    def _readouts(self) -> set[str]:
        return {n for n, s in self.specs().items() if s.get("kind") == "readout"}


def _settings_key(settings: dict) -> str:
    return json.dumps(list(settings.items()))


def _json(value: Any) -> str:
    return json.dumps(value, separators=(",", ":"))


def _b64_length(count: int) -> int:
    """Characters of ``count`` bytes in base64."""
    return 4 * ((count + 2) // 3)


def _packed(tables: dict) -> tuple[str, str]:
    """The tables as a page carries them: JSON (the matrices as ``[offset,
    count]`` into one float64 buffer) and that buffer, each zlib-compressed
    and in base64."""
    offsets, parts, offset = [], [], 0
    for text in tables.get("matrices", []):
        data = base64.b64decode(text)
        offsets.append([offset, len(data) // 8])
        parts.append(data)
        offset += len(data) // 8
    text = json.dumps({**tables, "matrices": offsets}, separators=(",", ":")).encode()
    return (base64.b64encode(zlib.compress(text, 6)).decode("ascii"),
            base64.b64encode(zlib.compress(b"".join(parts), 6)).decode("ascii"))


def table_size(tables: dict) -> int:
    """Bytes of ``tables`` as a page carries them (:func:`pack_tables`)."""
    return sum(len(part) for part in _packed(tables))


def pack_tables(state: dict) -> dict:
    """The state with its tables packed for a page: ``"tables_z"`` (JSON)
    and ``"matrices_z"`` (the pooled ``W``, float64), each base64 of zlib
    data; ``static_model.js`` unpacks them."""
    packed = {k: v for k, v in state.items() if k != "tables"}
    if "tables" in state:
        packed["tables_z"], packed["matrices_z"] = _packed(state["tables"])
    return packed


def saved_state(figure: Any, tables: bool = True, budget: int = BUDGET) -> dict:
    """The page model of ``figure`` as a JSON-able dict, with (``tables``) what
    it shows at every stop of each control.

    Parameters
    ----------
    figure : LiveFigure or its page widget
    tables : bool, default True
        Also compute ``"tables"`` (see the module); False: the synced traits only.
    budget : int, optional
        The tables' compressed size at most (bytes, default :data:`BUDGET`):
        products of pairs are left out and sliders made coarser to fit
        (``tables["steps"]`` says by how much, ``tables["left_out"]``
        which products went).

    Returns
    -------
    dict
        ``{trait: value, "_bytes": [...], "tables": {...}}``; the figure is
        as it was before.
    """
    if not isinstance(budget, int) or isinstance(budget, bool) or budget <= 0:
        raise ValueError(f"budget must be a positive whole number of bytes, got {budget!r}")
    page = _page_of(figure)
    with page.hold_sync(), _unheard(page), _pictures_by_state(page):
        return _saved_state(page, tables, budget)


@contextlib.contextmanager
def _unheard(page: Any) -> Iterator[None]:
    """Nothing goes to a page while the figure is moved through its stops
    (no answers, no echoes of the values set, no trait updates: they are
    held by ``hold_sync`` and go once, as they are at the end)."""
    if "_send" in vars(page):
        yield
        return
    page._send = lambda *args, **kwargs: None
    try:
        yield
    finally:
        del page._send


def _saved_state(page: Any, tables: bool, budget: int) -> dict:
    saver = _Saver(page)
    state: dict[str, Any] = {}
    for name, value in saver.base.items():
        state[name] = base64.b64encode(value).decode("ascii") if isinstance(value, bytes) \
            else value
    state["_bytes"] = sorted(n for n, v in saver.base.items() if isinstance(v, bytes))
    if not tables:
        return state
    saver.coordinates()
    coordinates = saver.tables.coordinates
    most = MAX_STOPS
    while True:
        saver.tables = _Tables(saver.base)
        saver.tables.coordinates = coordinates
        saver.star(most)
        size = saver.tables.size()
        if size <= budget or most <= 11:
            break
        most = max(11, most // 2 + 1)
    left_out = saver.pairs(budget)
    saver.picks()
    saver.follows()
    result = saver.tables.as_dict()
    result["left_out"] = left_out
    saver.restore()
    state["tables"] = result
    return state
