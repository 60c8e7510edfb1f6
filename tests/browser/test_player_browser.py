"""The animation player from ``splinekit.animate.to_html`` in headless Chromium,
opened from a file with no server and no network: the buttons show their
icons and Play runs the frames."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

import splinekit as sk  # noqa: E402
from splinekit import animate  # noqa: E402

pytestmark = pytest.mark.filterwarnings("ignore:Animation was deleted without rendering")


def test_player_plays_offline_with_visible_buttons(chromium, tmp_path, screenshots):
    keys = sk.KeyframeAnimation([0, 1, 2, 3], [[0.0, 0.0], [2.0, 1.0], [4.0, 0.0], [6.0, 1.0]])
    movie = animate.animate_2d(keys, frames=12, figsize=(4, 3), fps=25)
    page_file = tmp_path / "player.html"
    page_file.write_text(f"<!doctype html><html><body>{animate.to_html(movie)}</body></html>")

    context = chromium.new_context(viewport={"width": 640, "height": 560})
    page = context.new_page()
    requests, errors = [], []
    page.on("request", lambda request: requests.append(request.url))
    page.on("pageerror", lambda error: errors.append(str(error)))
    try:
        page.goto(page_file.as_uri())
        slider = page.locator("input.anim-slider")
        slider.wait_for()
        image = page.locator("img[id^='_anim_img']")
        first = image.get_attribute("src")
        # every button shows an icon of about one letter's size
        buttons = page.locator(".anim-buttons button")
        assert buttons.count() == 9
        for k in range(9):
            box = buttons.nth(k).locator("svg").bounding_box()
            assert box is not None and 8 <= box["width"] <= 24 and 8 <= box["height"] <= 24
        page.locator(".anim-buttons").screenshot(path=str(screenshots / "player-buttons.png"))
        page.locator("button[title='Play']").click()
        page.wait_for_function(
            "document.querySelector('input.anim-slider').value > 2", timeout=5000
        )
        page.locator("button[title='Pause']").click()
        assert image.get_attribute("src") != first  # the picture moved on
        frame = int(slider.input_value())
        page.locator("button[title='Next frame']").click()
        assert int(slider.input_value()) == (frame + 1) % 12 or frame == 11
        page.screenshot(path=str(screenshots / "player.png"))
    finally:
        context.close()
    assert errors == []
    # nothing was fetched but the page itself (frames are data URIs)
    assert [url for url in requests if not url.startswith("data:")] == [page_file.as_uri()]
    assert np.all([not url.startswith("http") for url in requests])
