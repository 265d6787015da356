"""The uncertainty-area map of the paper's Fig. 1(c).

Fig. 1(c): "Map showing the area of projection for the true target at [x, y, 0]. The camera
pose is estimated to have position [0, 0, 5] m and roll, pitch and yaw angles as 0 radians.
Maximum image noise is ±5 pixels." Section III: it plots "the maximum area of backprojection
over all possible noisy measurements of the target, and all possible true robot poses".
:func:`uncertainty_map` computes that over a grid of target positions in the footprint of the
estimated pose (:func:`mgc.sensing.backprojection.max_region_areas`, or the region of the
nominal pixel with ``statistic="nominal"``); :func:`plot_uncertainty_map` draws it.
The paper does not state the pose bounds of Fig. 1(c) nor the camera; we use the
Section VII-A bounds and :data:`~mgc.sensing.camera.DEFAULT_CAMERA` unless told otherwise.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mgc import plotting
from mgc.errors import InvalidArgumentError
from mgc.sensing.backprojection import DEFAULT_YAW_SAMPLES, max_region_areas, target_regions
from mgc.sensing.camera import DEFAULT_CAMERA, SECTION_VII_UNCERTAINTY, Camera, Pose, Uncertainty
from mgc.sensing.footprint import footprint_vertices, in_view

__all__ = ["SensingMap", "uncertainty_map", "plot_uncertainty_map", "MAP_STATISTICS"]

MAP_STATISTICS = ("max", "nominal")


@dataclass(frozen=True, eq=False)
class SensingMap:
    """Region area (m^2) over a grid of ground targets; ``area[j, i]`` is at
    ``(xs[i], ys[j])`` and is 0 where ``in_view`` is false."""

    xs: np.ndarray
    ys: np.ndarray
    area: np.ndarray
    in_view: np.ndarray
    camera: Camera
    pose: Pose
    uncertainty: Uncertainty
    statistic: str
    yaw_samples: int

    def summary(self) -> dict:
        a = self.area[self.in_view]
        return {"min_area_m2": float(a.min()), "max_area_m2": float(a.max()),
                "mean_area_m2": float(a.mean()), "points_in_view": int(a.size)}

    def to_dict(self) -> dict:
        """JSON-ready: parameters, summary, and the grid (``null`` outside the view)."""
        grid = np.where(self.in_view, self.area, np.nan)
        return {
            "figure": "Fig. 1(c), Tokekar, Isler, Franchi (IROS 2014)",
            "statistic": self.statistic,
            "camera": self.camera.to_dict(),
            "pose": self.pose.as_array().tolist(),
            "uncertainty": self.uncertainty.to_dict(),
            "yaw_samples": self.yaw_samples,
            "summary": self.summary(),
            "xs_m": self.xs.tolist(),
            "ys_m": self.ys.tolist(),
            "area_m2": [[None if math.isnan(v) else float(v) for v in row] for row in grid],
        }


def uncertainty_map(camera: Camera | None = None, pose: Pose | None = None,
                    uncertainty: Uncertainty | None = None, *, grid: int = 41,
                    statistic: str = "max", yaw_samples: int = DEFAULT_YAW_SAMPLES
                    ) -> SensingMap:
    """Fig. 1(c): the region area for true targets at the centres of a ``grid x grid``
    lattice of cells over the bounding box of the footprint of the estimated ``pose``
    (default ``[0, 0, 5]`` m, level); a symmetric setup gives a symmetric map.

    ``statistic="max"`` is the paper's maximum over every possible measurement;
    ``"nominal"`` uses the pixel the target falls in seen from the estimate.

    >>> m = uncertainty_map(grid=3)
    >>> m.area.shape, bool(m.in_view[1, 1]), bool(0.5 < m.area[1, 1] < 2.0)
    ((3, 3), True, True)
    """
    camera = DEFAULT_CAMERA if camera is None else camera
    pose = Pose(0.0, 0.0, 5.0) if pose is None else pose
    uncertainty = SECTION_VII_UNCERTAINTY if uncertainty is None else uncertainty
    if not isinstance(pose, Pose):
        raise InvalidArgumentError("pose", pose, "must be an mgc.sensing.Pose")
    if statistic not in MAP_STATISTICS:
        raise InvalidArgumentError("statistic", statistic,
                                   f"must be one of {', '.join(MAP_STATISTICS)}")
    if isinstance(grid, bool) or not isinstance(grid, (int, np.integer)) or not 2 <= grid <= 400:
        raise InvalidArgumentError("grid", grid, "must be an integer in [2, 400]")
    p = pose.as_array()
    fp = footprint_vertices(camera, p)
    lo, hi = fp.min(axis=0), fp.max(axis=0)
    # Cell centres, not edges: no point lies on the footprint's boundary, where rounding
    # would decide "in view" differently on opposite sides of a symmetric footprint.
    centres = (np.arange(grid) + 0.5) / grid
    xs = lo[0] + centres * (hi[0] - lo[0])
    ys = lo[1] + centres * (hi[1] - lo[1])
    X, Y = np.meshgrid(xs, ys)
    pts = np.stack([X, Y], axis=-1).reshape(-1, 2)
    seen = in_view(camera, p, pts)
    area = np.zeros(pts.shape[0])
    if seen.any():
        if statistic == "max":
            area[seen], _ = max_region_areas(camera, p, pts[seen], uncertainty,
                                             yaw_samples=yaw_samples)
        else:
            area[seen] = target_regions(camera, p, pts[seen], uncertainty,
                                        yaw_samples=yaw_samples).areas
    return SensingMap(xs, ys, area.reshape(grid, grid), seen.reshape(grid, grid), camera, pose,
                      uncertainty, statistic, int(yaw_samples))


def plot_uncertainty_map(smap: SensingMap, path: str | Path, *, dpi: float | None = None
                         ) -> Path:
    """Draw ``smap`` (colour bar in m^2, axes in metres) to ``path``; the format comes from the
    extension (:mod:`mgc.plotting`: ``.png``, ``.pdf``, ``.svg``, ...; ``dpi`` for raster)."""

    plotting.check_path(path, dpi=dpi)
    data = np.ma.masked_where(~smap.in_view, smap.area)
    u, p, cam = smap.uncertainty, smap.pose, smap.camera
    title = (f"{'Maximum' if smap.statistic == 'max' else 'Nominal'} uncertainty-region area\n"
             f"camera at [{p.x:g}, {p.y:g}, {p.z:g}] m")
    caption = (f"±{u.pixels:g} px, ±{100 * u.x:g} cm, ±{math.degrees(u.yaw):.1f}° yaw, "
               f"±{math.degrees(u.roll):.2f}° roll and pitch; {cam.width_px}x{cam.height_px} "
               f"px, HFOV {cam.horizontal_fov_deg:.0f}°. Fig. 1(c) of Tokekar, Isler, Franchi "
               "(2014); grey: out of view.")
    with plotting.figure(path, width="column", aspect=0.9, title=title, caption=caption,
                         dpi=dpi) as (fig, ax):
        ax.grid(False)
        ax.set_facecolor("0.9")
        mesh = ax.pcolormesh(smap.xs, smap.ys, data, shading="nearest", cmap="viridis",
                             rasterized=True)
        bar = fig.colorbar(mesh, ax=ax)
        bar.set_label("region area (m$^2$)")
        ax.set_aspect("equal")
        plotting.axis_labels(ax, "x (m)", "y (m)")
    return Path(path)
