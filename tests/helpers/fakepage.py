"""A page attached to a live figure, without a browser: what a test needs
to talk to a widget as page.js does (see splinekit/widgets/page.py), and
the pictures the kernel draws for it."""

import io

import numpy as np
from PIL import Image


def pixels(png: bytes) -> np.ndarray:
    """A PNG as an RGBA array."""
    return np.asarray(Image.open(io.BytesIO(png)).convert("RGBA"))


def pictures_without_layers(live):
    """``(background, without, whole)`` of a live figure as RGBA arrays: the
    background the page gets, the whole static picture with the page's
    layers hidden, and the whole static picture. The background must equal
    ``without`` (every static artist, none of the page's)."""
    layers = [layer.artist for layer in live._layers.values()]
    background = pixels(live.painter.render(1.0).png)
    shown = [artist.get_visible() for artist in layers]
    for artist in layers:
        artist.set_visible(False)
    try:
        without = pixels(live.to_png())
    finally:
        for artist, visible in zip(layers, shown, strict=True):
            artist.set_visible(visible)
    return background, without, pixels(live.to_png())


class FakePage:
    """A page attached to a widget: its messages go in through the widget's
    comm handler, what the kernel sends is recorded."""

    def __init__(self, live, dpr=1.0):
        self.live, self.canvas = live, live.page
        self.sent, self.images = [], []
        self.canvas.send = lambda content, buffers=None: self.sent.append(content)
        self.canvas.observe(lambda change: self.images.append(change["new"]),
                            names="image_meta")
        self.seq = 0
        self.say({"type": "view", "dpr": dpr, "fit": 1.0})

    def say(self, content):
        """Send ``content`` as the page does (numbered, unless it is about
        the view or a picture); returns its number."""
        if content["type"] not in ("view", "image-ack"):
            self.seq += 1
            content = {**content, "seq": self.seq}
        self.canvas._receive(self.canvas, content, [])
        return content.get("seq")

    def ack_image(self):
        """The page shows the picture the model holds (the one it found when
        it opened, or the last one sent)."""
        meta = self.images[-1] if self.images else self.canvas.image_meta
        self.say({"type": "image-ack", "version": meta["version"]})

    @property
    def acks(self):
        return [m["seq"] for m in self.sent if m.get("type") == "ack"]
