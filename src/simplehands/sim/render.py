"""Offscreen frames and video of an episode, on machines without a display or GPU.

MuJoCo renders through EGL (Mesa's software llvmpipe works: 42-69 fps at 320x240, measured) when
``MUJOCO_GL=egl`` is set before MuJoCo is first imported; the CLI sets it. A
:class:`FrameRecorder` is passed to ``run_grasp(recorder=...)``: it renders one frame
every ``1/fps`` simulated seconds, writes PNG files into a folder and/or an MP4 via
imageio-ffmpeg (the optional ``video`` extra), each written atomically.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from simplehands._atomic import atomic_path
from simplehands.errors import SimpleHandsError
from simplehands.sim.physics import Physics

#: Highest point the camera looks at (m): the hand parks 1 m up during a bin drop.
LOOK_MAX_Z = 0.25


class FrameRecorder:
    """Collect frames of an episode at a fixed simulated frame rate.

    Parameters
    ----------
    width, height : int
        Frame size in pixels (at most the model's 640 x 480 offscreen buffer).
    fps : float
        Frames per simulated second.
    """

    def __init__(self, width: int = 320, height: int = 240, fps: float = 25.0) -> None:
        self.width, self.height, self.fps = int(width), int(height), float(fps)
        self.frames: list[NDArray[np.uint8]] = []
        self._renderer: Any = None
        self._camera: Any = None
        self._option: Any = None
        self._next = 0.0

    def __call__(self, physics: Physics) -> None:
        if physics.time + 1e-9 < self._next:
            return
        self._next = physics.time + 1.0 / self.fps
        model, data = physics._handles()
        if self._renderer is None:
            try:
                self._renderer = mujoco.Renderer(model, self.height, self.width)
            except Exception as exc:  # GL back-ends fail in many ways
                raise SimpleHandsError(
                    f"offscreen rendering is unavailable ({exc}); set MUJOCO_GL=egl or osmesa"
                ) from None
            cam = mujoco.MjvCamera()
            cam.type = mujoco.mjtCamera.mjCAMERA_FREE
            cam.distance = 0.45
            cam.elevation = -25.0
            cam.azimuth = 135.0
            self._camera = cam
            # The hand's geoms are in the collision group 3, hidden by default.
            self._option = mujoco.MjvOption()
            self._option.geomgroup[:] = 1
        # Follow the palm, so the grasp stays in view through the withdraw, but not up
        # to where it waits while a bin's objects fall.
        look = physics.palm_pose()[0] + np.array([0.0, 0.0, -0.02])
        look[2] = min(look[2], LOOK_MAX_Z)
        self._camera.lookat[:] = look
        self._renderer.update_scene(data, self._camera, self._option)
        self.frames.append(self._renderer.render().copy())

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

    def write_frames(
        self, folder: str | os.PathLike[str], *, on_frame: Callable[[], None] | None = None
    ) -> list[Path]:
        """Write ``frame_00000.png`` ... into ``folder``; returns the paths.

        ``on_frame`` is called after each frame is written (a progress bar's step).
        """
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.image as mpimg

        out = Path(folder)
        out.mkdir(parents=True, exist_ok=True)
        paths = []
        for i, frame in enumerate(self.frames):
            path = out / f"frame_{i:05d}.png"
            with atomic_path(path) as tmp:
                mpimg.imsave(tmp, frame, format="png")
            paths.append(path)
            if on_frame is not None:
                on_frame()
        return paths

    def write_video(
        self, path: str | os.PathLike[str], *, on_frame: Callable[[], None] | None = None
    ) -> Path:
        """Encode the frames as an H.264 MP4 (needs imageio-ffmpeg).

        ``on_frame`` is called after each frame is encoded (a progress bar's step).
        """
        try:
            import imageio_ffmpeg
        except ImportError:
            raise SimpleHandsError(
                "--video needs imageio-ffmpeg: pip install 'simplehands[video]'"
            ) from None
        if not self.frames:
            raise SimpleHandsError("no frames were recorded")
        with atomic_path(path) as tmp:
            writer = imageio_ffmpeg.write_frames(
                str(tmp),
                (self.width, self.height),
                fps=self.fps,
                macro_block_size=8,
                ffmpeg_log_level="error",
            )
            writer.send(None)
            for frame in self.frames:
                writer.send(np.ascontiguousarray(frame))
                if on_frame is not None:
                    on_frame()
            writer.close()
        return Path(path)
