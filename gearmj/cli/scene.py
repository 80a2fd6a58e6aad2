"""``gearmj scene MODEL -o F.xml [--png F.png]``: write the MuJoCo scene (MJCF + involute mesh assets) of a pair or
a train, and/or an offscreen picture of it (:mod:`gearmj.mj.render`)."""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from gearmj.cli import common
from gearmj.errors import ModelError


def register(sub) -> None:
    parser = common.add_command(sub, "scene", "write the MuJoCo scene (MJCF and mesh assets) of a model, "
                                "or a picture of it", run)
    parser.add_argument("-o", "--output", type=common.output_file,
                        help="MJCF file to write; meshes go to <stem>_assets/")
    parser.add_argument("--png", metavar="FILE.png", type=common.plot_file,
                        help="render the scene offscreen (light, camera framing every gear) to this PNG")
    parser.add_argument("--size", type=picture_size, default=(1200, 800), metavar="WxH",
                        help="picture size in pixels (default 1200x800)")
    parser.add_argument("--renderer", choices=("auto", "mujoco", "software"), default="auto",
                        help="mujoco = MuJoCo's OpenGL renderer, headless (EGL or OSMesa); software = matplotlib; "
                             "auto (default) = mujoco where an OpenGL context can be made, else software")


def picture_size(text: str) -> tuple[int, int]:
    """argparse ``type`` for ``WxH`` in pixels (the renderer checks the range)."""
    width, sep, height = text.lower().partition("x")
    if not (sep and width.isdigit() and height.isdigit()):
        raise argparse.ArgumentTypeError(f"{text!r} is not WxH in pixels (e.g. 1200x800)")
    return int(width), int(height)


def run(args) -> int:
    from gearmj.mj.scene import write_scene
    from gearmj.model.planetary import at_helical_dof
    from gearmj.system import compile_system

    if not (args.output or args.png):
        raise ModelError("gearmj scene needs -o FILE.xml, --png FILE.png or both.")
    system = compile_system(at_helical_dof(common.train_from_args(args), None), laws=False)  # a helical set: 12
    with tempfile.TemporaryDirectory(prefix="gearmj-scene-") as scratch:
        files = write_scene(system, args.output or Path(scratch) / "scene.xml")
        payload = {"scene": str(files[0]) if args.output else None,
                   "assets": [str(f) for f in files[1:]] if args.output else []}
        lines = [f"wrote {files[0]} and {len(files) - 1} mesh assets"] if args.output else []
        if args.png:
            from gearmj.mj.render import RenderOptions, render_scene

            width, height = args.size
            picture = render_scene(files[0], args.png, RenderOptions(width, height, renderer=args.renderer))
            payload |= {"png": str(picture.path), "renderer": picture.renderer}
            lines.append(f"rendered {picture.path} ({width}x{height}) with {picture.renderer}")
            if picture.note:
                common.warn(args, f"{picture.note}; the picture was painted by matplotlib instead.")
    common.emit(args, payload, "\n".join(lines))
    return 0
