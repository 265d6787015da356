"""``mgc sensing-map``: the uncertainty-area map of the paper's Fig. 1(c).

Renders the maximum uncertainty-region area over true target positions ``[x, y, 0]`` for a
camera whose pose is estimated at ``[0, 0, ALTITUDE]`` m, level, with ``±PIXELS`` pixel noise
and the Section VII-A pose bounds (±5 cm, ±pi/18 yaw, ±pi/48 roll and pitch), for a stated
camera (default 640x480 px, 60 degree horizontal field of view). The figure goes to ``-o``
in the format its extension names (.png, .pdf, .svg, .eps, .ps; ``--dpi`` for raster; default
``sensing-map.png``; with ``--json`` and no ``-o`` no figure is written) and a summary is
printed, or the whole grid as JSON with ``--json``. A bad extension is refused (exit 2) before
any work.
"""

from __future__ import annotations

import argparse
import json
import math

NAME = "sensing-map"
HELP = "render the Fig. 1(c) map of the uncertainty-region area over target positions"


def _resolution(text: str) -> tuple[int, int]:
    try:
        w, h = text.lower().split("x")
        return int(w), int(h)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT (e.g. 640x480), got {text!r}")


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("-o", "--output", dest="out", metavar="FILE", default=None,
                        help="figure to write; the extension (.png, .pdf, .svg, .eps, .ps) "
                             "chooses the format (default: sensing-map.png, none with --json)")
    parser.add_argument("--dpi", type=float, default=None,
                        help="resolution of a raster figure (default: the house style's 200)")
    parser.add_argument("--json", action="store_true", help="print the grid and summary as JSON")
    parser.add_argument("--altitude", type=float, default=5.0,
                        help="estimated camera height in metres (default 5)")
    parser.add_argument("--resolution", type=_resolution, default=(640, 480),
                        metavar="WxH", help="image size in pixels (default 640x480)")
    parser.add_argument("--fov", type=float, default=60.0,
                        help="field of view in degrees (default 60)")
    parser.add_argument("--fov-axis", choices=("horizontal", "vertical", "diagonal"),
                        default="horizontal", help="image axis the FOV spans (default horizontal)")
    parser.add_argument("--pixels", type=float, default=5.0,
                        help="maximum pixel noise, ± pixels (default 5)")
    parser.add_argument("--position", type=float, default=0.05,
                        help="maximum position error per axis, ± metres (default 0.05)")
    parser.add_argument("--yaw", type=float, default=math.degrees(math.pi / 18),
                        help="maximum yaw error, ± degrees (default 10 = pi/18)")
    parser.add_argument("--tilt", type=float, default=math.degrees(math.pi / 48),
                        help="maximum roll and pitch error, ± degrees (default 3.75 = pi/48)")
    parser.add_argument("--grid", type=int, default=41, help="grid points per axis (default 41)")
    parser.add_argument("--statistic", choices=("max", "nominal"), default="max",
                        help="max over possible measurements (the paper's) or the nominal pixel "
                             "(default: max)")


def run(args: argparse.Namespace) -> int:
    from mgc.files import check_output_path
    from mgc.plotting import check_path
    from mgc.sensing import Camera, Pose, Uncertainty, plot_uncertainty_map, uncertainty_map

    from mgc.errors import InvalidArgumentError

    out = args.out if args.out is not None else (None if args.json else "sensing-map.png")
    if out is not None:  # before the work: the format (extension), the dpi and the path
        check_path(out, dpi=args.dpi)
        check_output_path(out)
    elif args.dpi is not None:
        raise InvalidArgumentError("--dpi", args.dpi, "applies only when a figure is written")
    camera = Camera.from_fov(args.resolution[0], args.resolution[1], args.fov, axis=args.fov_axis)
    pose = Pose(0.0, 0.0, args.altitude)
    unc = Uncertainty(pixels=args.pixels, x=args.position, y=args.position, z=args.position,
                      roll=math.radians(args.tilt), pitch=math.radians(args.tilt),
                      yaw=math.radians(args.yaw))
    smap = uncertainty_map(camera, pose, unc, grid=args.grid, statistic=args.statistic)
    if out is not None:
        plot_uncertainty_map(smap, out, dpi=args.dpi)
    if args.json:
        doc = smap.to_dict()
        doc["figure"] = out
        print(json.dumps(doc))
        return 0
    s = smap.summary()
    print(f"camera: {camera.describe()}")
    print(f"estimated pose: [0, 0, {args.altitude:g}] m, level; bounds ±{unc.pixels:g} px, "
          f"±{unc.x:g} m, ±{args.yaw:g} deg yaw, ±{args.tilt:g} deg roll/pitch")
    print(f"{args.statistic} region area over {s['points_in_view']} target positions in view: "
          f"min {s['min_area_m2']:.4f}, mean {s['mean_area_m2']:.4f}, "
          f"max {s['max_area_m2']:.4f} m^2")
    if out is not None:
        print(f"wrote {out}")
    return 0
