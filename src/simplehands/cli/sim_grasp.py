"""``simplehands sim grasp|bin|export|view``: thin commands over ``simplehands.sim``."""

from __future__ import annotations

import dataclasses
import math
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import click

from simplehands.cli.guard import FRICTION, SEED, FiniteFloat
from simplehands.cli.output import emit, json_option
from simplehands.cli.sim_barrett import is_barrett
from simplehands.cli.sim_objects import find_seed, save_recording, single_object
from simplehands.errors import SimpleHandsError

#: Object sizes: the hand spans about 10 cm; half a metre is far beyond any grasp.
LENGTH = FiniteFloat(0.0, 0.5, low_open=True, unit="m")


def _hand_options(f: Callable[..., Any]) -> Callable[..., Any]:
    options = [
        click.option(
            "--coupling",
            type=click.Choice(["four-spring", "stall", "three-spring"]),
            default=None,
            help="How the fingers are coupled to the actuator (Sec. 2.2) [default: four-spring].",
        ),
        click.option(
            "--finger-offset",
            type=FiniteFloat(-math.pi, math.pi, unit="rad"),
            default=None,
            help="theta_0 of the finger springs for three-spring, rad [default: pi/2].",
        ),
        click.option(
            "--hand",
            "hand_name",
            default=None,
            help="Hand design: simple, bin, paper-bin, FILE.toml (its episode settings too), "
            "or barrett (the BH8-280 of Sec. 3, table scene; grasp and export) "
            "[default: simple].",
        ),
        click.option(
            "--hand-friction",
            "--friction",
            "friction",
            type=FRICTION,
            default=None,
            help="Hand (palm and finger) friction [default: the design's].",
        ),
        click.option(
            "--scene-friction",
            type=FRICTION,
            default=None,
            help="Friction of the objects, table and bin [default: 0 on the table and palm; "
            "in the bin the campaigns' BIN_FRICTION].",
        ),
        click.option(
            "--hand-file",
            type=click.Path(dir_okay=False, path_type=Path),
            default=None,
            help="TOML file with a [hand] table (SimpleHandSpec fields); flags override it.",
        ),
        click.option("--seed", type=SEED, default=0, show_default=True, help="Random seed."),
    ]
    for opt in reversed(options):
        f = opt(f)
    return f


def _object_options(f: Callable[..., Any]) -> Callable[..., Any]:
    options = [
        click.option(
            "--object",
            "object_name",
            default="sphere",
            show_default=True,
            help="Catalog name: sphere, cylinder, box, capsule, prism345, prism:..., mesh:PATH.",
        ),
        click.option("--radius", type=LENGTH, default=None, help="Object radius, m."),
        click.option("--length", type=LENGTH, default=None, help="Object length, m."),
        click.option(
            "--density",
            type=FiniteFloat(0.0, 1e5, low_open=True, unit="kg/m^3"),
            default=None,
            help="Object density, kg/m^3.",
        ),
        click.option(
            "--scale",
            type=FiniteFloat(0.0, 1e3, low_open=True, unit="m per file unit"),
            default=None,
            help="Scale of a mesh file's coordinates to m (0.001 for a file in mm).",
        ),
        click.option(
            "--offset-xy",
            type=(FiniteFloat(-0.5, 0.5, unit="m"), FiniteFloat(-0.5, 0.5, unit="m")),
            default=(0.0, 0.0),
            show_default=True,
            help="Object offset from the hand axis (palm: on the palm), m.",
        ),
    ]
    for opt in reversed(options):
        f = opt(f)
    return f


def _media_options(f: Callable[..., Any]) -> Callable[..., Any]:
    f = click.option(
        "--frames",
        "frames_dir",
        type=click.Path(file_okay=False, path_type=Path),
        default=None,
        help="Write PNG frames into this folder.",
    )(f)
    return click.option(
        "--video",
        type=click.Path(dir_okay=False, path_type=Path),
        default=None,
        help="Write an MP4 of the episode (imageio-ffmpeg).",
    )(f)


def _design(kw: dict[str, Any]) -> Any:
    """The resolved hand design of ``--hand`` (``simple`` by default), flags applied."""
    from simplehands.hands.registry import resolve_hand

    if kw.get("hand_name") is not None and kw["hand_file"] is not None:
        raise SimpleHandsError("--hand and --hand-file: give one of them")
    design = resolve_hand(kw.get("hand_name") or "simple")
    return design.with_hand(**_hand(kw, design.hand).to_dict())


def _hand(kw: dict[str, Any], default: Any = None) -> Any:
    from simplehands.hands import SimpleHandSpec

    if is_barrett(kw):
        raise SimpleHandsError("--hand barrett runs only 'sim grasp' and 'sim export'")
    if kw["hand_file"] is not None:
        base = _hand_file(kw["hand_file"])
    else:
        base = default if default is not None else SimpleHandSpec()
    data = base.to_dict()
    # Flags given on the command line override the hand file; absent ones do not.
    for flag, field in (
        ("coupling", "coupling"),
        ("friction", "friction"),
        ("finger_offset", "finger_offset"),
    ):
        if kw[flag] is not None:
            data[field] = kw[flag]
    return SimpleHandSpec.from_dict(data)


def _hand_file(path: Path) -> Any:
    """The hand of a TOML file; an unreadable or malformed file is one line."""
    from simplehands.cli.guard import read_toml
    from simplehands.hands import SimpleHandSpec

    read_toml("--hand-file", path)  # OSError, non-UTF-8 and bad TOML as one line
    return SimpleHandSpec.from_toml(path)


def _scene(kw: dict[str, Any], kind: str) -> Any:
    from simplehands.geometry import parse_object_counts
    from simplehands.sim import BIN_FRICTION, SceneSpec

    friction = kw["scene_friction"]
    if kind == "bin":
        # The campaigns' bin friction, so `sim bin --hand NAME` runs a campaign's grasp.
        objects = parse_object_counts(kw["objects"])
        friction = BIN_FRICTION if friction is None else friction
        step = {} if kw.get("timestep") is None else {"timestep": kw["timestep"]}
        return SceneSpec(
            kind="bin",
            objects=objects,
            friction=friction,
            contacts=kw.get("contacts", "soft"),
            **step,
        )
    return SceneSpec(
        kind=kind,
        objects=((single_object(kw), 1),),
        offset_xy=kw["offset_xy"],
        friction=0.0 if friction is None else friction,
    )


def _prepare_gl() -> None:
    # Offscreen rendering needs a GL back-end chosen before MuJoCo is imported.
    if "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY"):
        os.environ["MUJOCO_GL"] = "egl"


def _run(kind: str, kw: dict[str, Any], as_json: bool, shake: bool, sweep: bool) -> None:
    _prepare_gl()
    import numpy as np

    from simplehands.cli.guard import writable_dir, writable_file
    from simplehands.sim import EpisodeSpec, bin_episode, run_grasp

    # Validate before any work: a destination that cannot be written fails only at the end.
    if kw.get("video") is not None:
        writable_file("--video", Path(kw["video"]))
    if kw.get("frames_dir") is not None:
        writable_dir("--frames", Path(kw["frames_dir"]))
    if is_barrett(kw):
        from simplehands.cli.sim_barrett import grasp_barrett

        return grasp_barrett(kw, kind, as_json)
    design = _design(kw)
    hand = design.hand
    scene = _scene(kw, kind)
    # The design's episode settings (reach depth, sweep offset) over the bin episode:
    # `sim bin --hand bin` runs the grasp a campaign runs. The control period stays
    # 40 ms at any --timestep (EpisodeSpec.steps_per_chunk).
    base = bin_episode if scene.kind == "bin" else EpisodeSpec
    episode = base(shake=shake, sweep=sweep, **design.episode_overrides())
    recorder = None
    if kw.get("video") is not None or kw.get("frames_dir") is not None:
        from simplehands.sim.render import FrameRecorder

        recorder = FrameRecorder()
    seed, tried = kw["seed"], 1
    if kw.get("until_held") is not None:
        seed, tried = find_seed(hand, scene, episode, kw)
    outcome = run_grasp(
        hand, scene, rng=np.random.default_rng(seed), episode=episode, recorder=recorder
    )
    result: dict[str, Any] = outcome.to_dict()
    result["hand"] = hand.to_dict()
    result["design"] = design.to_dict()
    result["scene"] = scene.to_dict()
    result["episode"] = dataclasses.asdict(episode)
    result["steps_per_chunk"] = episode.steps_per_chunk(scene.timestep)
    result["seed"] = seed
    result["seeds_tried"] = tried
    save_recording(recorder, kw, result, progress=False if as_json else None)
    emit(result, as_json, summary=_summary(result))


def _summary(r: dict[str, Any]) -> str:
    import math

    enc = ", ".join(f"{math.degrees(v):.2f}" if v == v else "nan" for v in r["encoders"])
    lines = [
        f"{r['scene']['kind']} grasp: status {r['status']}"
        + (f" ({r['detail']})" if r["detail"] else ""),
        f"  held {r['n_held']} of {len(r['held'])} objects",
        f"  encoders (deg): {enc}",
        f"  {r['steps']} steps, {r['sim_time']:.2f} s simulated,"
        f" {r['wall_time'] * 1e3:.0f} ms wall",
    ]
    for name, pose, held in zip(r["object_names"], r["object_poses"], r["held"], strict=True):
        if held:
            x, y, z = (1e3 * v for v in pose[:3])
            lines.append(f"  {name} in the hand at ({x:.1f}, {y:.1f}, {z:.1f}) mm")
    if r["seeds_tried"] > 1:  # --until-held moved on from --seed
        lines.append(f"  seed {r['seed']} ({r['seeds_tried']} seeds tried)")
    for key in ("video", "frames"):
        if key in r:
            lines.append(f"  {key}: {r[key]}")
    return "\n".join(lines)


@click.command()
@_object_options
@click.option(
    "--scene",
    "scene_kind",
    type=click.Choice(["table", "palm"]),
    default="table",
    show_default=True,
    help="table: reach from above; palm: palm-up, object on the palm (Sec. 2).",
)
@_hand_options
@_media_options
@json_option
def grasp(scene_kind: str, as_json: bool, **kw: Any) -> None:
    """One blind grasp of a single object: reach, close, settle, withdraw."""
    _run(scene_kind, kw, as_json, shake=False, sweep=False)


@click.command("bin")
@click.option(
    "--objects",
    default="cylinder:10",
    show_default=True,
    help="Objects in the bin as name:count,... (e.g. cylinder:10,prism345:8).",
)
@click.option("--shake", is_flag=True, help="Shake the bin before the grasp.")
@click.option("--sweep", is_flag=True, help="Sweep the objects into a heap first (Fig. 3).")
@click.option(
    "--until-held",
    type=click.IntRange(0, 100),
    default=None,
    help="Try seeds from --seed on until a grasp holds this many parts (e.g. 2: Fig. 3's "
    "double capture), then run and record that one.",
)
@click.option(
    "--timestep",
    type=click.Choice(["0.002", "0.001", "0.0005"]),
    default=None,
    callback=lambda _ctx, _p, v: None if v is None else float(v),
    help="MuJoCo step of the bin, s [default: the --contacts profile's, 0.002 soft, 0.001 hard].",
)
@click.option(
    "--contacts",
    type=click.Choice(["soft", "hard"]),
    default="soft",
    show_default=True,
    help="Bin contact profile: hard keeps every penetration within issue 12's bounds "
    "(1 ms step, cylinders as 24-face prisms, the shaken bin moved every 2 ms) at 2-3x "
    "the CPU (docs/derivations/contacts.md).",
)
@click.option(
    "--max-seeds",
    type=click.IntRange(1, 10000),
    default=200,
    show_default=True,
    help="Seeds --until-held tries at most.",
)
@_hand_options
@_media_options
@json_option
def bin_grasp(shake: bool, sweep: bool, as_json: bool, **kw: Any) -> None:
    """One blind grasp in a bin of randomly dropped objects."""
    _run("bin", kw, as_json, shake=shake, sweep=sweep)


def _scene_options(fn: Any) -> Any:
    """``--scene`` and ``--objects``, shared by ``export`` and ``view``."""
    fn = click.option("--objects", default=None, help="Bin objects as name:count,... (bin scene).")(
        fn
    )
    return click.option(
        "--scene",
        "scene_kind",
        type=click.Choice(["table", "palm", "bin"]),
        default="table",
        show_default=True,
    )(fn)


def _export_scene(kw: dict[str, Any], kind: str) -> tuple[Any, Any]:
    hand = _design(kw).hand
    if kind == "bin":
        kw = {**kw, "objects": kw["objects"] or "cylinder:10"}
    return hand, _scene(kw, kind)


@click.command()
@_object_options
@_scene_options
@_hand_options
@click.option(
    "--out",
    type=click.Path(dir_okay=False, path_type=Path),
    required=True,
    help="Where to write the MJCF.",
)
@json_option
def export(scene_kind: str, out: Path, as_json: bool, **kw: Any) -> None:
    """Write the exact MJCF model an episode with these options runs."""
    from simplehands._atomic import write_text_atomic
    from simplehands.cli.guard import writable_file
    from simplehands.sim.physics import compile_model
    from simplehands.sim.scene import scene_mjcf

    writable_file("--out", out)
    if is_barrett(kw):
        from simplehands.cli.sim_barrett import export_barrett

        return export_barrett(kw, scene_kind, out, as_json)
    hand, scene = _export_scene(kw, scene_kind)
    xml = scene_mjcf(hand, scene).xml
    model = compile_model(xml)  # never write a model that does not compile
    write_text_atomic(out, xml)
    result = {"out": str(out), "nbody": model.nbody, "ngeom": model.ngeom, "nu": model.nu}
    emit(result, as_json, summary=f"wrote {out} ({model.nbody} bodies, {model.ngeom} geoms)")


@click.command()
@_object_options
@_scene_options
@_hand_options
def view(scene_kind: str, **kw: Any) -> None:
    """Open MuJoCo's interactive viewer on the scene (needs a display)."""
    if not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY")):
        raise SimpleHandsError(
            "sim view needs a display (none found: DISPLAY is unset); "
            "use 'sim grasp --video out.mp4' instead"
        )
    import mujoco.viewer

    from simplehands.sim.physics import compile_model
    from simplehands.sim.scene import scene_mjcf

    hand, scene = _export_scene(kw, scene_kind)
    mujoco.viewer.launch(compile_model(scene_mjcf(hand, scene).xml))
