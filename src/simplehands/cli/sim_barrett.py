"""``simplehands sim grasp|export --hand barrett``: the Barrett BH8-280 on the table (Sec. 3)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from simplehands.cli.output import emit
from simplehands.cli.sim_objects import save_recording, single_object
from simplehands.errors import ParameterError, SimpleHandsError


def is_barrett(kw: dict[str, Any]) -> bool:
    """Whether ``--hand`` names a design of the Barrett kind (``hands.registry``)."""
    from simplehands.hands.registry import resolve_hand

    name = kw.get("hand_name")
    return name is not None and resolve_hand(name).kind == "barrett"


def barrett_hand(kw: dict[str, Any]) -> Any:
    """The ``--hand`` design's Barrett spec, with ``--friction`` applied when given."""
    from dataclasses import replace

    from simplehands.hands.registry import resolve_hand

    if kw.get("hand_file") is not None:
        raise ParameterError(
            "--hand-file", str(kw["hand_file"]), "no hand file with --hand barrett"
        )
    if kw.get("coupling") is not None or kw.get("finger_offset") is not None:
        raise ParameterError("--coupling", kw.get("coupling"), "unset with --hand barrett")
    hand = resolve_hand(kw["hand_name"]).hand
    return hand if kw.get("friction") is None else replace(hand, friction=kw["friction"])


def barrett_scene(kw: dict[str, Any], scene_kind: str) -> Any:
    """The table scene with the catalog object of ``--object``."""
    from simplehands.sim.barrett_scene import BarrettScene

    if scene_kind != "table":
        raise ParameterError("--scene", scene_kind, "table with --hand barrett (Sec. 3.2)")
    return BarrettScene(single_object(kw), friction=kw["scene_friction"] or 0.5)


def export_barrett(kw: dict[str, Any], scene_kind: str, out: Path, as_json: bool) -> None:
    """Write the Barrett table scene's MJCF (it must compile first)."""
    from simplehands._atomic import write_text_atomic
    from simplehands.sim.barrett_scene import barrett_scene_mjcf
    from simplehands.sim.physics import compile_model

    xml = barrett_scene_mjcf(barrett_hand(kw), barrett_scene(kw, scene_kind))
    model = compile_model(xml)
    write_text_atomic(out, xml)
    result = {"out": str(out), "nbody": model.nbody, "ngeom": model.ngeom, "nu": model.nu}
    emit(result, as_json, summary=f"wrote {out} ({model.nbody} bodies, {model.ngeom} geoms)")


def grasp_barrett(kw: dict[str, Any], scene_kind: str, as_json: bool) -> None:
    """One Barrett grasp of the object in a resting pose drawn with ``--seed``."""
    import numpy as np

    from simplehands.geometry import resting_poses, sample_resting_poses
    from simplehands.sim.barrett_episode import run_barrett_grasp

    if kw.get("video") is not None and Path(kw["video"]).is_dir():
        raise SimpleHandsError(f"--video {kw['video']} is a folder, expected a file name")
    hand, scene = barrett_hand(kw), barrett_scene(kw, scene_kind)
    rests = resting_poses(scene.obj)
    poses, face = sample_resting_poses(
        scene.obj, 1, rng=np.random.default_rng(kw["seed"]), poses=rests
    )
    recorder = None
    if kw.get("video") is not None or kw.get("frames_dir") is not None:
        from simplehands.sim.render import FrameRecorder

        recorder = FrameRecorder()
    out = run_barrett_grasp(hand, scene, poses[0, 3:], recorder=recorder)
    result: dict[str, Any] = {
        "hand": hand.to_dict(),
        "object": scene.obj.to_dict(),
        "resting_pose": rests[int(face[0])].label,
        "encoders": [float(v) for v in out.encoders],
        "encoder_names": list(hand.encoder_names),
        "broke_away": [bool(v) for v in out.broke_away],
        "captured": out.captured,
        "links_on_object": list(out.links_on_object),
        "final_pose": [float(v) for v in out.final_pose],
        "status": out.status,
        "steps": out.steps,
        "sim_time": out.sim_time,
        "seed": kw["seed"],
    }
    save_recording(recorder, kw, result, progress=False if as_json else None)
    enc = ", ".join(f"{math.degrees(v):.1f}" for v in result["encoders"])
    lines = [
        f"barrett grasp of {scene.obj.name} ({result['resting_pose']}): status {out.status}",
        f"  captured: {out.captured}; broke away: {result['broke_away']}",
        f"  encoders (deg; spread, prox/dist x3): {enc}",
    ]
    lines += [f"  {k}: {result[k]}" for k in ("video", "frames") if k in result]
    emit(result, as_json, summary="\n".join(lines))
