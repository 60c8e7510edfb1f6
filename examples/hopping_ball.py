"""A Luxo-style hopping ball, keyframed in 2-D, written to a GIF.

    python examples/hopping_ball.py [OUTPUT.gif] [--frames N] [--keys KEYS.json]

The ball's keys alternate between ground contacts and apexes; the timing
(fast at the contact, slow at the top, easing to rest at the end) is what
gives it weight. Optionally the key set is also written to a JSON key file.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

from splinekit import animate  # noqa: E402
from splinekit.keyfile import save_keys  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default=Path(__file__).with_name("hopping_ball.gif"))
    parser.add_argument("--frames", type=int, default=72)
    parser.add_argument("--fps", type=float, default=24.0)
    parser.add_argument("--keys", type=Path, default=None, help="also save the keys as JSON")
    arguments = parser.parse_args()

    radius = 0.35
    ball = animate.hopping_ball(radius=radius)
    movie = animate.animate_2d(
        ball,
        frames=arguments.frames,
        outline=animate.circle_outline(radius),
        axis_length=radius,
        ground=0.0,
        fps=arguments.fps,
        title="hopping ball: Kochanek-Bartels keys, corners at the contacts",
    )
    path = animate.save_gif(movie, arguments.output, fps=arguments.fps)
    print(f"wrote {path} ({arguments.frames} frames, {len(ball.times)} keys, "
          f"t in [{ball.domain[0]:g}, {ball.domain[1]:g}])")
    if arguments.keys is not None:
        print(f"wrote {save_keys(ball, arguments.keys)}")


if __name__ == "__main__":
    main()
