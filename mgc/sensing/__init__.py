"""Sensing: the camera footprint and backprojection-uncertainty quality model of Section III.

A downward camera on a robot sees a ground target at a pixel; with bounded pixel noise and a
bounded error in the robot's pose, the target can be anywhere in an *uncertainty region* of
the ground, and the larger the region the worse the tracking (Tokekar, Isler, Franchi,
"Multi-Target Visual Tracking With Aerial Robots", IROS 2014, doi:10.1109/IROS.2014.6942986,
Section III and Fig. 1).

Modules: :mod:`~mgc.sensing.camera` (Camera, Pose, Uncertainty, projection, conventions),
:mod:`~mgc.sensing.footprint` (image footprint, in-view test),
:mod:`~mgc.sensing.backprojection` (pixel and pixel-square backprojection, uncertainty
region), :mod:`~mgc.sensing.quality` (named quality functions and the plug-in
:func:`trajectory_qualities`), :mod:`~mgc.sensing.trajectories` (candidates that may change
altitude), :mod:`~mgc.sensing.maps` (Fig. 1(c)) and :mod:`~mgc.sensing.validation` (the model
against Section VII-A: the camera of the paper's footprint, the fitted field of view, the
centroid-error gap; import it explicitly). Importing this package loads numpy only; shapely
and matplotlib load when a polygon or a plot is asked for.
"""

from mgc.sensing.backprojection import (APPROXIMATION_NOTE, DEFAULT_YAW_SAMPLES, Regions,
                                        backproject_pixel, backproject_point, dense_region,
                                        max_region_areas, nominal_pixels, pixel_square,
                                        quantise, target_regions, uncertainty_region,
                                        uncertainty_regions)
from mgc.sensing.camera import (DEFAULT_CAMERA, FOV_AXES, MOUNT_DOWN, SECTION_VII_UNCERTAINTY,
                                Camera, Pose, Uncertainty, camera_rotation, pixel_rays,
                                project, rotation_matrix)
from mgc.sensing.footprint import footprint, footprint_vertices, in_view, sees_ground
from mgc.sensing.maps import SensingMap, plot_uncertainty_map, uncertainty_map
from mgc.sensing.quality import (QUALITY_FUNCTIONS, QualityFunction, instant_qualities,
                                 quality_kinds, trajectory_qualities)
from mgc.sensing.trajectories import candidate_labels, candidate_trajectories

__all__ = [
    "Camera", "Pose", "Uncertainty", "DEFAULT_CAMERA", "SECTION_VII_UNCERTAINTY", "FOV_AXES",
    "MOUNT_DOWN", "rotation_matrix", "camera_rotation", "pixel_rays", "project",
    "footprint", "footprint_vertices", "in_view", "sees_ground",
    "quantise", "pixel_square", "backproject_point", "backproject_pixel",
    "uncertainty_regions", "uncertainty_region", "target_regions", "nominal_pixels",
    "max_region_areas", "dense_region", "Regions", "DEFAULT_YAW_SAMPLES", "APPROXIMATION_NOTE",
    "QUALITY_FUNCTIONS", "QualityFunction", "trajectory_qualities", "instant_qualities",
    "quality_kinds", "candidate_trajectories", "candidate_labels",
    "SensingMap", "uncertainty_map", "plot_uncertainty_map",
]
