"""The `--shape` and `--shapes-file` options shared by predict, demo and campaign."""

from __future__ import annotations

SHAPE_HELP = ("box:WxL (m, W along the object's x), polygon:X1,Y1,X2,Y2,... (object frame, m, in order around "
              "the outline) or an MIT outline name: rect1-3, tri1-3, ellip1-3, hex, butter")


def add_shape_arguments(p, required: bool = False, repeat: bool = False, default: str | None = None) -> None:
    """Add --shape (repeatable when `repeat`: one grid cell per value) and --shapes-file."""
    if repeat:
        p.add_argument("--shape", action="append", default=None, metavar="SHAPE",
                       help=SHAPE_HELP + f"; repeat for a grid dimension (default {default})")
    else:
        p.add_argument("--shape", required=required, default=default, metavar="SHAPE",
                       help=SHAPE_HELP + (f" (default {default})" if default else ""))
    p.add_argument("--shapes-file", default=None, metavar="PATH",
                   help="the MIT shapes.json for shape names (default $PUSHLAB_SHAPES, else "
                        "../shared/data/mit-push/shapes.json beside the project)")
