"""A live figure saved for a page without a kernel: its state and what it shows
at every stop of its controls.

:func:`saved_state` reads the figure's page widget (its synced traits, the
same the page gets from a kernel) and, with ``tables=True``, moves every
control through the path the page takes (a page-set ``values``, as when a
control is let go), one at a time from the saved values, and writes down
what the page would then get: each entry a *patch*, the traits that differ
from the saved state; a target's points are added and removed as the page
does it too, for each count its editor allows. ``static_model.js`` serves
the page module from it.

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
    selection); ``counts``: per target that takes new points, what the page
    gets at other counts of its points (below).

``counts``
    ``{target: {"selector": name, "sets": [...]}}``: ``selector``, the
    control whose value is the selected point's index (or None). Each set:
    ``set``, the settings its counts were recorded under (``{}``, the saved
    ones, or a menu's option, ``{"kind": 3}``); ``count``, the saved count;
    ``step``, how many points an add or a removal makes or takes; ``add``,
    ``"insert"`` where the page places a new point itself (into the
    nearest edge of the control polygon, or after the point ``after``), or
    None (the kernel splits a piece: adding works in Jupyter only);
    ``remove``, ``"one"`` (that point) or ``"joint"`` (a joint and its two
    handles; a handle alone refused) or None; ``patches``: ``{count:
    patch}`` as the kernel sent it after points were added or removed to
    that count, without what the page has of its own then (its points, the
    selection, the selector's and the coordinates' values, the data of the
    kernel's layers that follow the points, hidden until Jupyter);
    ``fewest`` / ``most``: ``{"count", "patch"}``, the kernel's refusal (its
    message) to remove / add at that count; ``handle``: ``{"patch"}``, its
    refusal to remove a handle alone; ``left_out``: counts the budget left
    out (the page says they work in Jupyter). Each step was made through
    the page's messages and checked to be the one the page makes itself
    (``static_model.js``); the saved settings' counts come first, nearest
    the saved count first, those nearest it in a share of the budget
    (:data:`COUNTS_SHARE`) before the products of pairs.

A patch holds ``image`` as an index into ``images`` (its ``image_meta``
without ``version``), ``weights`` as ``{layer: index into matrices}``
beside ``weights_index`` (without ``version``), ``update`` and ``values``
as the keys that differ (merged over the saved ones), ``update`` without
``seq``; every other trait as it is.

Everything is computed by the kernel as after the move itself, and the
figure is put back exactly as it was (checked: a figure that does not come
back raises :class:`RuntimeError`).

A page carries the state packed (:func:`pack_tables`): the tables and the
bytes traits that compress as zlib data, which ``static_model.js`` unpacks.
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

__all__ = ["BUDGET", "COUNTS_SHARE", "MAX_STOPS", "pack_tables", "saved_state",
           "table_size"]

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
#: Point counts take at most this share of the room the controls' own
#: stops leave before the products of pairs; the rest after them, as they fit.
COUNTS_SHARE = 0.5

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
        self.counts: dict[str, dict] = {}
        # what size() keeps between calls
        self._patch_texts: dict[int, tuple[dict, tuple, list[str]]] = {}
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

    def _patches(self) -> list[dict]:
        """Every patch that may hold pool indices: entries', picks', counts'."""
        return ([e["patch"] for e in self.entries] + [p for ps in self.picks.values() for p in ps]
                + [patch for table in self.counts.values() for record in table["sets"]
                   for patch in record["patches"].values()])

    def prune(self) -> None:
        """Drop pooled pictures and matrices no patch uses, renumbered."""
        patches = self._patches()
        used_images = sorted({p["image"] for p in patches if "image" in p})
        used = sorted({i for p in patches for i in p.get("weights", {}).values()})
        image_map = {old: new for new, old in enumerate(used_images)}
        matrix_map = {old: new for new, old in enumerate(used)}
        for patch in patches:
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
            elif key == "counts":
                text = self._counts_json()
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
        return '{"set":' + _json(entry["set"]) + ',"patch":' + self._patch_json(patch) + "}"

    def _counts_json(self) -> str:
        """``_json(self.counts)``, each count's patch as :meth:`_patch_json`."""
        def record_json(record: dict) -> str:
            return "{" + ",".join(_json(key) + ":" + (
                "{" + ",".join(_json(count) + ":" + self._patch_json(patch)
                               for count, patch in value.items()) + "}"
                if key == "patches" else _json(value)) for key, value in record.items()) + "}"

        return "{" + ",".join(_json(target) + ":{" + ",".join(
            _json(key) + ":" + ("[" + ",".join(record_json(r) for r in value) + "]"
                                if key == "sets" else _json(value))
            for key, value in table.items()) + "}"
            for target, table in self.counts.items()) + "}"

    def _patch_json(self, patch: dict) -> str:
        """``_json(patch)``: its text kept but for its pool indices, which
        :meth:`prune` renumbers."""
        seen = self._patch_texts.get(id(patch))
        if seen is None or seen[0] is not patch or seen[1] != tuple(patch):
            pieces, text = [], "{"
            for number, (key, value) in enumerate(patch.items()):
                text += ("," if number else "") + _json(key) + ":"
                if key in ("image", "weights"):
                    pieces.append(text)
                    text = ""
                else:
                    text += _json(value)
            pieces.append(text + "}")
            seen = self._patch_texts[id(patch)] = (patch, tuple(patch), pieces)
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
                "pair_steps": self.pair_steps, "counts": self.counts}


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
        #: the products pairs() kept, what each cost, at how many stops
        self._pairs: tuple[list, dict, dict] = ([], {}, {})
        #: counts(): the figure's inputs as saved (once swept), the targets
        #: swept under each option of a menu too, what a count next to the
        #: saved one cost
        self._inputs: dict[str, Any] | None = None
        self._swept: set[str] = set()
        self._count_cost = 0
        #: the patches of each count set not yet kept: (fewer points, more), nearest first
        self._waiting: dict[int, tuple[list, list]] = {}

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
        is disabled, or what it shows at a stop), each at its fewest stops,
        as many as fit in ``budget`` bytes of tables (the dearest left out
        first); returns the pairs left out. :meth:`refine` makes them finer."""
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
        # every product at the fewest stops first (the dearest go until the
        # rest fits); refine() makes them finer where there is room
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
        self._pairs = ([w for w in wanted if f"{w[0]} x {w[2]}" not in left_out], spent, chosen)
        self._pair_steps()
        return sorted(left_out)

    def refine(self, budget: int) -> None:
        """The products :meth:`pairs` kept, finer where they fit in
        ``budget`` bytes of tables (cheapest first): a product's entries
        replaced by finer ones."""
        wanted, spent, chosen = self._pairs
        levels = sorted(PAIR_STOPS)
        start = self.tables.size()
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
        self._pair_steps()

    def _pair_steps(self) -> None:
        wanted, _, chosen = self._pairs
        self.tables.pair_steps = {f"{m}={o} x {s}": _stops(spec, chosen[(m, o, s)])[1]
                                  for m, o, s, spec in wanted
                                  if _stops(spec, chosen[(m, o, s)])[1] is not None}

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

    # -- point counts ---------------------------------------------------------------------
    def counts(self, budget: int, limit: int | None = None, others: bool = False) -> None:
        """What the page gets at each point count of a target that takes new
        points (``tables.counts``), kept while the tables fit in ``budget``
        bytes, nearest the saved count first: ``limit``, only while they fit
        in that many (the others wait for a later call); ``others``, also
        under each option of a menu (each swept while there is room for
        about one count). The saved settings are swept once, at the
        first call: the target's points added or removed one step at a time
        through the page's messages, each step checked to be the one the
        page makes itself (``static_model.js``), the figure put back exactly
        after each sweep (checked)."""
        owner = getattr(self.driver.page, "_owner", None)
        if owner is None or not callable(getattr(owner, "_apply", None)):
            return
        if self._inputs is None:
            self._inputs = owner.state
            for spec in (self.base.get("scene") or {}).get("targets", []):
                target = spec.get("name")
                if not spec.get("addable") or target not in self.tables.picks:
                    continue
                simple, selector = self._selector(target)
                if simple:
                    table = self.tables.counts[target] = {"selector": selector, "sets": []}
                    self._count_set(table, target, {}, budget, owner)
        for target, table in list(self.tables.counts.items()):
            for record in table["sets"]:
                self._keep_counts(record, budget, limit)
            if others and target not in self._swept:
                self._swept.add(target)
                for settings in self._count_settings():
                    # room for about one more count (the saved settings' next one)
                    if budget - self.tables.size() < self._count_cost:
                        break
                    record = self._count_set(table, target, settings, budget, owner)
                    if record is not None:
                        self._keep_counts(record, budget)
                        if not record["patches"]:
                            break  # the next option's counts do not fit either

    def _count_set(self, table: dict, target: str, settings: dict, budget: int,
                   owner: Any) -> dict | None:
        """The counts of ``target`` under ``settings`` (set as the page sets
        them), swept: removed down to the fewest points, then added up to the
        most (as far as their patches could fit in what is left of
        ``budget``); their patches wait to be kept (:meth:`_keep_counts`)."""
        saved = self._inputs
        record: dict[str, Any] = {"set": dict(settings), "count": 0, "step": 0, "add": None,
                                  "remove": None, "patches": {}}
        for name, value in settings.items():
            self.set(name, value)
        here = self.tables.difference(self.driver.snapshot())
        if settings and "message" in here:  # the option does not take these points
            self._put_back(owner, saved, {})
            return None
        start = owner.state, here
        record["count"] = len(self._points(target))
        room = [budget - self.tables.size()]  # what the waiting patches may take, roughly
        selector = table["selector"]
        below = self._sweep_down(record, target, selector, owner, start, room)
        self._put_back(owner, *start)
        if record["remove"] == "joint" and record.get("fewest", {}).get("count") != record["count"]:
            before = self.tables.difference(self.driver.snapshot())
            refusal = self._refusal(before, self._send({"type": "remove", "target": target,
                                                        "index": 1}))
            if refusal is not None:  # a handle alone does not go
                record["handle"] = {"patch": refusal}
            self._put_back(owner, *start)
        above = self._sweep_up(record, target, selector, owner, start, room)
        self._put_back(owner, saved, {})
        self._waiting[id(record)] = (below, above)
        table["sets"].append(record)
        return record

    def _keep_counts(self, record: dict, budget: int, limit: int | None = None) -> None:
        """The waiting patches of ``record`` into the tables, nearest the
        saved count first, while they fit in ``budget`` bytes: a direction
        ends at its first count that does not fit (the page goes there one
        step at a time). ``limit``: only while they fit in that many; the
        rest wait."""
        below, above = self._waiting.get(id(record), ([], []))
        saved_count = record["count"]
        before = self.tables.size()
        while below or above:
            side = below if below and (not above or saved_count - below[0][0]
                                       <= above[0][0] - saved_count) else above
            count, patch = side.pop(0)
            record["patches"][str(count)] = self.tables.pooled(patch)
            after = self.tables.size()
            if after > (budget if limit is None else min(budget, limit)):
                del record["patches"][str(count)]
                self.tables.prune()
                if after <= budget:  # within the budget, beyond the limit: later
                    side.insert(0, (count, patch))
                    break
                record.setdefault("left_out", []).extend(c for c, _ in [(count, patch), *side])
                side.clear()
                before = self.tables.size()
                continue
            if abs(count - saved_count) == 1 and not record["set"]:
                self._count_cost = max(self._count_cost, after - before)
            before = after

    def finish_counts(self) -> None:
        """The count tables as the page reads them: the refusals only where
        the page can go, sets with nothing in them left out."""
        for target, table in list(self.tables.counts.items()):
            for record in list(table["sets"]):
                below, above = self._waiting.pop(id(record), ([], []))
                left = record.get("left_out", []) + [c for c, _ in below + above]
                if left:
                    record["left_out"] = sorted(set(left))
                reached = [record["count"], *(int(c) for c in record["patches"])]
                for end, count in (("fewest", min), ("most", max)):
                    if end in record and record[end]["count"] != count(reached):
                        del record[end]
                if not record["patches"] and "fewest" not in record and "most" not in record:
                    table["sets"].remove(record)
            if not table["sets"]:
                del self.tables.counts[target]

    def _selector(self, target: str) -> tuple[bool, str | None]:
        """The control that shows which point of ``target`` is selected (its
        value the point's index), as the presses' patches show it: a press
        on point ``i`` selects it and shows ``i`` there and the point's
        coordinates, nothing else. ``(False, None)`` when a press shows more
        (the page cannot select a point of another count by itself)."""
        update = self.base.get("update") or {}
        coordinates = {n for n, c in self.tables.coordinates.items() if c["target"] == target}
        picks = self.tables.picks[target]
        showing = None
        for index, pick in enumerate(picks):
            selected = pick.get("update", {}).get("selected", update.get("selected", {}))
            if (set(pick) - {"update", "values"} or set(pick.get("update", {})) - {"selected"}
                    or selected != {**update.get("selected", {}), target: index}):
                return False, None
            values = {**self.values, **pick.get("values", {})}
            here = {n for n, v in values.items()
                    if type(v) is int and v == index and n not in coordinates}
            showing = here if showing is None else showing & here
        changed = set().union(*(set(p.get("values", {})) for p in picks)) - coordinates
        if not changed:
            return True, None
        if len(changed) > 1 or not changed <= (showing or set()):
            return False, None
        return True, changed.pop()

    def _count_settings(self) -> Iterator[dict]:
        """The other settings counts are recorded under: each option of a
        menu (one the tables hold)."""
        held = {_settings_key(e["set"]) for e in self.tables.entries if len(e["set"]) == 1}
        for name, spec in self.specs().items():
            if spec.get("kind") not in ("menu", "toggle") or not self.movable(spec):
                continue
            for option in self.tables.stops.get(name, []):
                settings = {name: option}
                if not _same(option, self.values.get(name)) and _settings_key(settings) in held:
                    yield settings

    def _sweep_down(self, record: dict, target: str, selector: str | None, owner: Any,
                    start: tuple[dict, dict], room: list[int]) -> list[tuple[int, dict]]:
        """Points of ``target`` removed one step at a time, each as the page
        removes one itself (the rule found at the first step, which is also
        made with another point, to the same patch); the counts' patches,
        nearest first. Ends at the kernel's refusal (``record["fewest"]``)
        or where the patches would take more than ``room``."""
        below: list[tuple[int, dict]] = []
        rule = None
        for k in itertools.count():
            points = self._points(target)
            count = len(points)
            index = count - 1 if k == 0 else _removed_at(rule, count, k)
            before = self.tables.difference(self.driver.snapshot())
            snap = self._send({"type": "remove", "target": target, "index": index})
            after = snap["update"]["points"][target]
            if len(after) == count:
                refusal = self._refusal(before, snap)
                if refusal is not None:
                    record["fewest"] = {"count": count, "patch": refusal}
                self._clear_message()
                break
            rule = rule or {1: "one", 3: "joint"}.get(count - len(after))
            if not self._removed_as_page_does(snap, target, selector, rule, points, index):
                break
            patch = self._own(self.tables.difference(snap), target, selector)
            if k == 0:  # the count reached by removing the first point instead
                self._put_back(owner, *start)
                snap = self._send({"type": "remove", "target": target, "index": 0})
                other = self._own(self.tables.difference(snap), target, selector)
                if (not self._removed_as_page_does(snap, target, selector, rule, points, 0)
                        or patch is None or _comparable(other, target) != _comparable(
                            patch, target)):
                    break
            if patch is None:
                break
            record["remove"], record["step"] = rule, count - len(after)
            below.append((len(after), patch))
            room[0] -= _cost(patch)
            if room[0] < 0:
                break
        return below

    def _sweep_up(self, record: dict, target: str, selector: str | None, owner: Any,
                  start: tuple[dict, dict], room: list[int]) -> list[tuple[int, dict]]:
        """Points of ``target`` added one at a time, each where the page puts
        it itself (by turns a double-click near an edge, beyond an end, the
        Insert key; the first one also elsewhere, to the same patch); the
        counts' patches, nearest first. Ends at the kernel's refusal
        (``record["most"]``), at an add the page cannot make itself (a piece
        split in two), or where the patches would take more than ``room``."""
        above: list[tuple[int, dict]] = []
        for k in itertools.count() if record["step"] in (0, 1) else ():
            points = self._points(target)
            count = len(points)
            message, index = self._add_at(target, points, k)
            before = self.tables.difference(self.driver.snapshot())
            snap = self._send(message)
            if len(snap["update"]["points"][target]) == count:
                refusal = self._refusal(before, snap)
                if refusal is not None:
                    record["most"] = {"count": count, "patch": refusal}
                self._clear_message()
                break
            if not self._added_as_page_does(snap, target, selector, points, message["xy"],
                                            index):
                break
            patch = self._own(self.tables.difference(snap), target, selector)
            if k == 0:  # the count reached by adding a point elsewhere
                self._put_back(owner, *start)
                message, index = self._add_at(target, points, 1)
                snap = self._send(message)
                other = self._own(self.tables.difference(snap), target, selector)
                if (not self._added_as_page_does(snap, target, selector, points, message["xy"],
                                                 index)
                        or patch is None or _comparable(other, target) != _comparable(
                            patch, target)):
                    break
            if patch is None:
                break
            record["add"], record["step"] = "insert", 1
            above.append((count + 1, patch))
            room[0] -= _cost(patch)
            if room[0] < 0:
                break
        return above

    def _send(self, content: dict) -> dict:
        """A message of the page; the snapshot after its answer."""
        self.driver.message(content)
        self.driver.ack_pictures()
        return self.driver.snapshot()

    def _points(self, target: str) -> list:
        return self.driver.snapshot()["update"]["points"][target]

    def _put_back(self, owner: Any, state: dict, shown: dict) -> None:
        """The figure back at ``state`` (its inputs, as the figure had them),
        the page's traits then those of the saved state patched by ``shown``
        (checked)."""
        owner._apply(**state)
        self.driver.settle()
        self.driver.ack_pictures()
        if not shown:
            self.restore()
        elif self.tables.difference(self.driver.snapshot()) != shown:
            raise RuntimeError("the figure did not come back to where its points were "
                               "added and removed")

    def _refusal(self, before: dict, snap: dict) -> dict | None:
        """What a refused add or remove shows (its message only, or None)."""
        after = self.tables.difference(snap)
        changed = {k for k in set(before) | set(after) if before.get(k) != after.get(k)}
        if changed != {"message"} or not (after.get("message") or {}).get("error"):
            return None
        return {"message": after["message"]}

    def _own(self, difference: dict, target: str, selector: str | None) -> dict | None:
        """A count's difference without what the page has of its own: the
        points, which point is selected (the selector's and the coordinates'
        values), the data of the kernel's layers that follow the points
        (hidden until Jupyter). None where it cannot be told apart."""
        out = {k: v for k, v in difference.items() if k != "points"}
        scene = out.get("scene", self.base.get("scene", {}))
        following = {layer["id"] for layer in scene.get("layers", [])
                     if layer.get("source") == "data" and layer.get("target") == target}
        drop = {selector} | {n for n, c in self.tables.coordinates.items()
                             if c["target"] == target}
        for name, own in (("update", {"points", "selected"}), ("values", drop)):
            value = out.get(name)
            if value is None:
                continue
            if "full" in value:
                return None
            value = {k: v for k, v in value.items() if k not in own}
            if name == "update" and "data" in value:
                value["data"] = {k: v for k, v in value["data"].items() if k not in following}
            if value:
                out[name] = value
            else:
                del out[name]
        return out

    def _removed_as_page_does(self, snap: dict, target: str, selector: str | None,
                              rule: str | None, points: list, index: int) -> bool:
        """Whether a removal of ``index`` left what the page makes itself."""
        gone = _gone(rule, len(points), index) if rule else None
        if not gone:
            return False
        kept = [p for i, p in enumerate(points) if i not in gone]
        return self._shows(snap, target, selector, kept, min(gone[0], len(kept) - 1))

    def _added_as_page_does(self, snap: dict, target: str, selector: str | None, points: list,
                            xy: list, after: int | None) -> bool:
        """Whether an add at ``xy`` (after point ``after``) left what the page makes itself."""
        index = _nearest_edge(points, xy) if after is None else after + 1
        return self._shows(snap, target, selector, [*points[:index], list(xy), *points[index:]],
                           index)

    def _shows(self, snap: dict, target: str, selector: str | None, points: list,
               selected: int) -> bool:
        update = snap.get("update") or {}
        return (update.get("points", {}).get(target) == points
                and (update.get("selected") or {}).get(target) == selected
                and (selector is None or snap.get("values", {}).get(selector) == selected)
                and not (snap.get("message") or {}).get("error"))

    def _add_at(self, target: str, points: list, k: int) -> tuple[dict, int | None]:
        """The ``k``-th add of a sweep, as the page sends it: by turns a
        double-click near the middle of an edge, before the first point,
        beyond the last, or the Insert key after a point (``after``, the new
        point halfway to the next); within the view. Also ``after``."""
        count = len(points)
        turn = k % 5
        if turn == 2 or count < 2:
            after = (3 * k) % count
            return {"type": "add", "target": target, "xy": _between(points, after),
                    "after": after}, after
        if turn in (3, 4):
            a, b = (points[1], points[0]) if turn == 3 else (points[-2], points[-1])
            xy = [b[0] + 0.15 * (b[0] - a[0]), b[1] + 0.15 * (b[1] - a[1])]
        else:
            j = (7 * k + count // 2) % (count - 1)
            a, b = points[j], points[j + 1]
            xy = [(a[0] + b[0]) / 2 - 0.1 * (b[1] - a[1]), (a[1] + b[1]) / 2 + 0.1 * (b[0] - a[0])]
        axes = next((t["axes"] for t in self.base.get("scene", {}).get("targets", [])
                     if t["name"] == target), 0)
        limits = ((self.base.get("image_meta") or {}).get("axes") or [{}] * (axes + 1))[
            axes].get("limits")
        if limits:
            xy = [min(max(xy[0], min(limits[:2])), max(limits[:2])),
                  min(max(xy[1], min(limits[2:])), max(limits[2:]))]
        return {"type": "add", "target": target, "xy": xy}, None


def _nearest_edge(points: list, xy: list) -> int:
    """Where the page puts a point added at ``xy`` (``insertion`` in
    static_model.js, the same arithmetic): into the nearest edge of the
    polygon ``points``, before the first point or after the last one when
    it lies beyond that end of its nearest edge."""
    best, nearest, first, last = math.inf, 0, 0.0, 0.0
    for i in range(len(points) - 1):
        (ax, ay), (bx, by) = points[i][:2], points[i + 1][:2]
        ex, ey = bx - ax, by - ay
        length2 = ex * ex + ey * ey
        along = ((xy[0] - ax) * ex + (xy[1] - ay) * ey) / (length2 if length2 > 0 else 1.0)
        clipped = min(1.0, max(0.0, along))
        dx, dy = ax + clipped * ex - xy[0], ay + clipped * ey - xy[1]
        distance = math.sqrt(dx * dx + dy * dy)
        if distance < best:
            best, nearest = distance, i
        if i == 0:
            first = along
        last = along
    if nearest == 0 and first < 0:
        return 0
    if nearest == len(points) - 2 and last > 1:
        return len(points)
    return nearest + 1


def _gone(rule: str, count: int, index: int) -> list[int] | None:
    """The points a removal of point ``index`` takes (``removal`` in
    static_model.js): ``"one"``, that point; ``"joint"``, a joint (every
    third point) with its two handles, the first or last joint with the two
    beside it; None for a handle alone (refused)."""
    if rule == "one":
        return [index]
    if rule != "joint" or index % 3:
        return None
    if index == 0:
        return [0, 1, 2]
    if index == count - 1:
        return [count - 3, count - 2, count - 1]
    return [index - 1, index, index + 1]


def _removed_at(rule: str | None, count: int, k: int) -> int:
    """The point the ``k``-th removal of a sweep takes: by turns another one
    (a joint, for ``"joint"``)."""
    if rule == "joint":
        return 3 * ((2 * k + 1) % ((count - 1) // 3 + 1))
    return (3 * k + 1) % count


def _between(points: list, index: int) -> list[float]:
    """Where the page's Insert key puts a point after point ``index`` (as
    page.js does): halfway to the next, or beyond the last as far again as
    half its last edge."""
    a = points[index]
    if index + 1 < len(points):
        b = points[index + 1]
        return [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2]
    if index > 0:
        b = points[index - 1]
        return [a[0] + (a[0] - b[0]) / 2, a[1] + (a[1] - b[1]) / 2]
    return list(a)


def _cost(patch: dict) -> int:
    """Roughly what ``patch`` adds to the tables (its matrices compressed)."""
    data = b"".join(patch.get("weights", {}).values())
    return len(zlib.compress(data, 1)) if data else 64


def _comparable(patch: dict | None, target: str) -> Any:
    """A count's patch without the texts of the kernel's layers that follow
    ``target``'s points (hidden on the page), to compare two ways to it."""
    if patch is None or "scene" not in patch:
        return patch
    layers = []
    for layer in patch["scene"].get("layers", []):
        if layer.get("source") == "data" and layer.get("target") == target:
            layer = {**layer, "style": _without(layer.get("style"), "text")}
        layers.append(layer)
    return {**patch, "scene": {**patch["scene"], "layers": layers}}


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
    """The state packed for a page: its tables as ``"tables_z"`` (JSON) and
    ``"matrices_z"`` (the pooled ``W``, float64), each base64 of zlib data;
    the bytes traits that compress (``weights``, not the PNG) as base64 of
    zlib data too, under their own keys, listed in ``"_deflated"``.
    ``static_model.js`` unpacks them (its ``ready``)."""
    packed = {k: v for k, v in state.items() if k != "tables"}
    if "tables" in state:
        packed["tables_z"], packed["matrices_z"] = _packed(state["tables"])
    deflated = []
    for name in state.get("_bytes", []):
        data = base64.b64decode(state.get(name) or "")
        small = zlib.compress(data, 9)
        if len(small) < 0.75 * len(data):
            packed[name] = base64.b64encode(small).decode("ascii")
            deflated.append(name)
    if deflated:
        packed["_deflated"] = deflated
    return packed


def saved_state(figure: Any, tables: bool = True, budget: int = BUDGET) -> dict:
    """The page model of ``figure`` as a JSON-able dict, with (``tables``) what
    it shows at every stop of each control and at each count of its points.

    Parameters
    ----------
    figure : LiveFigure or its page widget
    tables : bool, default True
        Also compute ``"tables"`` (see the module); False: the synced traits only.
    budget : int, optional
        The tables' compressed size at most (bytes, default :data:`BUDGET`):
        products of pairs and point counts far from the saved one are left
        out and sliders made coarser to fit (``tables["steps"]`` says by how
        much, ``tables["left_out"]`` which products went, each count set's
        ``left_out`` which counts).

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
    saver.picks()
    saver.follows()
    # the counts nearest the saved one in a share of the room the stops leave
    saver.counts(budget, limit=round(size + COUNTS_SHARE * (budget - size)))
    left_out = saver.pairs(budget)
    saver.counts(budget, others=True)
    saver.refine(budget)
    saver.finish_counts()
    result = saver.tables.as_dict()
    result["left_out"] = left_out
    saver.restore()
    state["tables"] = result
    return state
