"""A camera flies around an object while looking at it, written to a GIF.

    python examples/camera_flight.py [OUTPUT.gif] [--frames N]

The camera's keys are positions and look-at points; the frame at every
moment points its z axis from the interpolated camera position to the
interpolated look-at point, with world +z as up. A smoothstep motion curve
eases the flight in and out along the arc length.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

import splinekit as sk  # noqa: E402
from splinekit import animate  # noqa: E402


def flight() -> sk.KeyframeAnimation:
    """Five camera keys on a rising arc around the origin, looking at a
    point that drifts from the object to a spot beside it."""
    angles = np.linspace(-0.9 * np.pi, 0.2 * np.pi, 5)
    positions = np.column_stack([6 * np.cos(angles), 6 * np.sin(angles), [1, 2, 3, 2.5, 4]])
    targets = np.array([[0, 0, 0], [0, 0, 0.5], [0.5, 0.5, 1], [1, 1, 1], [2, 1, 0.5]])
    return sk.KeyframeAnimation(
        [0.0, 1.0, 2.0, 3.0, 4.0], positions, look_at=targets, motion=sk.motion.smoothstep
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("output", nargs="?", default=Path(__file__).with_name("camera_flight.gif"))
    parser.add_argument("--frames", type=int, default=60)
    parser.add_argument("--fps", type=float, default=20.0)
    arguments = parser.parse_args()
    camera = flight()
    movie = animate.animate_camera(
        camera, frames=arguments.frames, fps=arguments.fps,
        title="camera: interpolated position and look-at point",
    )
    path = animate.save_gif(movie, arguments.output, fps=arguments.fps)
    print(f"wrote {path} ({arguments.frames} frames, {len(camera.times)} keys)")


if __name__ == "__main__":
    main()
