"""An offscreen camera on a world: PyBullet's TinyRenderer (software, no display, no
GPU), looking at a point from a stated distance and direction.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pybullet as pb
from numpy.typing import NDArray

from glbench.sim.world import World

__all__ = ["Camera"]


@dataclass(frozen=True)
class Camera:
    """Where the camera looks from, and its image.

    Attributes:
        width_px: image width [px].
        height_px: image height [px].
        distance_m: from the camera to the point it looks at [m].
        yaw_deg: the camera's heading about the world's z axis [deg].
        pitch_deg: its elevation (negative: looking down) [deg].
        fov_deg: the vertical field of view [deg].
    """

    width_px: int = 400
    height_px: int = 300
    distance_m: float = 0.45
    yaw_deg: float = 50.0
    pitch_deg: float = -25.0
    fov_deg: float = 50.0

    def render(self, world: World, target_m: Sequence[float]) -> NDArray[np.uint8]:
        """The world seen looking at ``target_m`` (world frame): an RGB image,
        ``height_px`` × ``width_px`` × 3.
        """
        c = world.client
        view = pb.computeViewMatrixFromYawPitchRoll(
            [float(v) for v in target_m], self.distance_m, self.yaw_deg, self.pitch_deg, 0.0, 2, physicsClientId=c
        )
        projection = pb.computeProjectionMatrixFOV(
            self.fov_deg, self.width_px / self.height_px, 0.02, 5.0, physicsClientId=c
        )
        _, _, rgba, _, _ = pb.getCameraImage(
            self.width_px,
            self.height_px,
            view,
            projection,
            renderer=pb.ER_TINY_RENDERER,
            flags=pb.ER_NO_SEGMENTATION_MASK,
            physicsClientId=c,
        )
        image = np.asarray(rgba, dtype=np.uint8).reshape(self.height_px, self.width_px, 4)
        return np.ascontiguousarray(image[:, :, :3])
