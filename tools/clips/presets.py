"""``tools/.venv/bin/python -m tools.clips.presets [--preview DIR]``: the pose presets, stated as turns
of each joint about the body's own axes (left, up, forward, or the bone; degrees from the model's rest
A-pose), turned into the model's XYZ Euler angles the way the clips' retargeting does
(``tools/atlas_learn/retarget.py``), the right side as the mirror image θ_R = (θx, −θy, −θz) of the turns
given for it. Writes
``src/model/poses/presetData.ts``; fails if an angle lies outside the joint limits. ``--preview`` also
draws each preset's skeleton from the front and the side (PNG) to check it by eye.
"""
import argparse
import json
from pathlib import Path

import numpy as np

from scipy.optimize import minimize
from scipy.spatial.transform import Rotation

from tools.atlas_build.rotations import matrix_to_euler_xyz
from tools.atlas_learn import dqs, limits
from tools.atlas_ref import forward as fw
from tools.atlas_ref.io import load_model

REPO = Path(__file__).resolve().parents[2]
MODEL_DIR = REPO / "public" / "models" / "default"
OUT = REPO / "src" / "model" / "poses" / "presetData.ts"


def both(*turns):
    """The same turns on the left joint and (mirrored) on the right one."""
    return {"L": list(turns), "R": list(turns)}


def sides(left, right):
    """Different turns per side, each stated as for the left joint."""
    return {"L": left, "R": right}


def mid(*turns):
    """Turns of a midline joint."""
    return {"": list(turns)}


# name -> (label, {joint (without .L/.R on a side): turns}). A turn is (axis, degrees) about the rest
# world's axes carried along by the parent's motion: x the body's left, y up, z forward; "bone" the joint's
# own bone. Signs for the left side: z+ raises the arm sideways, x− swings an arm or thigh forward, x+
# bends a knee, bone+ twists the left arm's front outwards. Turns compose in order. A hinge may instead
# take one of its anatomical motions (limits.TABLE): ("parent", 90) bends an elbow by 90°, ("back", 90) a knee.
# "reach" places the left (and, stated for the left, the right) elbow and wrist at points from the root
# (metres, x left, y up, z forward) by solving the arm's joints within their limits, from the turns given.
PRESETS = {
    "a-pose": ("A-pose", {}),
    "t-pose": ("T-pose", {"upperarm01": both(("z", 52)), "lowerarm01": both(("parent", -20))}),
    "relaxed": ("Relaxed", {
        "upperarm01": both(("z", -28), ("x", -4)), "lowerarm01": both(("parent", 12)),
        "upperleg01": both(("out", -2)), "head": mid(("x", 6))}),
    "sitting": ("Sitting", {
        "upperleg01": both(("fwd", 88), ("out", 4)), "lowerleg01": both(("back", 88)),
        "upperarm01": both(("z", -26), ("x", -18)), "lowerarm01": both(("parent", 45)),
        "spine03": mid(("x", 6))}),
    "walking": ("Walking", {
        "upperleg01": sides([("fwd", 22)], [("fwd", -14)]), "lowerleg01": sides([("back", 8)], [("back", 28)]),
        "foot": sides([("up", 0)], [("up", -8)]),
        "upperarm01": sides([("z", -28), ("x", 18)], [("z", -28), ("x", -18)]),
        "lowerarm01": sides([("parent", 10)], [("parent", 25)])}),
    "running": ("Running", {
        "spine05": mid(("x", 8)), "spine03": mid(("x", 5)),
        "upperleg01": sides([("fwd", 55)], [("fwd", -18)]), "lowerleg01": sides([("back", 75)], [("back", 95)]),
        "foot": sides([("up", -10)], [("up", -25)]),
        "upperarm01": sides([("z", -30), ("x", 40)], [("z", -30), ("x", -30)]),
        "lowerarm01": sides([("parent", 70)], [("parent", 60)])}),
    "arms-crossed": ("Arms crossed", {
        "upperarm01": both(("z", -35), ("x", -10)), "lowerarm01": both(("parent", 90)),
        "reach": {"L": {"elbow": [0.21, 0.12, 0.08], "wrist": [-0.08, 0.25, 0.2]},
                  "R": {"elbow": [0.21, 0.1, 0.1], "wrist": [-0.08, 0.2, 0.24]}}}),
    "hands-on-hips": ("Hands on hips", {
        "upperarm01": both(("z", -10)), "lowerarm01": both(("parent", 90)),
        "reach": {side: {"elbow": [0.4, 0.22, -0.06], "wrist": [0.2, 0.08, -0.02]} for side in "LR"}}),
}


def axis_rotation(axis, degrees):
    """[3,3] rotation of ``degrees`` about unit ``axis``."""
    return Rotation.from_rotvec(np.radians(degrees) * np.asarray(axis, float)).as_matrix()


WORLD_AXES = ("x", "y", "z", "bone")
_CONTEXT = {}


def anatomical_euler(j, motions):
    """[3] XYZ Euler radians of joint j's anatomical motions ((name, degrees) of ``limits.TABLE``: for a
    hinge, ``parent`` bends an elbow, ``back`` a knee), by the joint limits' axis rule."""
    world, names, parents = _CONTEXT["world"], _CONTEXT["names"], _CONTEXT["parents"]
    table = limits.TABLE[names[j]]
    order, signs = limits.axis_signs(j, table, world, names, parents)
    theta = np.zeros(3)
    for motion, degrees in motions:
        i = [m[0] for m in table].index(motion)
        theta[order[i]] += signs[i] * np.radians(degrees)
    return theta


def local_euler(j, turns, rest_world, parents):
    """[3] XYZ Euler radians of joint j: R(θ_j) = M_p0ᵀ Q M_p0 (tools/atlas_learn/retarget.py), where Q
    composes the turns in the rest world's axes."""
    anatomical = [(a, d) for a, d in turns if a not in WORLD_AXES]
    if anatomical:
        if len(anatomical) != len(turns):
            raise ValueError(f"joint {j}: turns mix world axes and anatomical motions")
        return anatomical_euler(j, anatomical)
    q = np.eye(3)
    for axis, degrees in turns:
        direction = rest_world[j][:, 1] if axis == "bone" else np.eye(3)["xyz".index(axis)]
        q = axis_rotation(direction, degrees) @ q
    m = rest_world[parents[j]]
    return matrix_to_euler_xyz(m.T @ q @ m)


ARM_CHAIN = ("upperarm01", "upperarm02", "lowerarm01", "lowerarm02")


def reach(theta, targets, names, parents, lower, upper):
    """Solves the left arm chain (``ARM_CHAIN``) of ``theta`` [J,3] in place, within the joint limits, so
    that the left elbow and wrist reach ``targets`` {"elbow", "wrist": [3] metres from the root, rest
    world axes} (least squares, with a small pull towards the starting angles)."""
    model = _CONTEXT["model"]
    chain = [names.index(f"{n}.L") for n in ARM_CHAIN]
    ends = {"elbow": names.index("lowerarm01.L"), "wrist": names.index("wrist.L")}
    start = theta[chain].ravel().copy()
    zero = np.zeros(len(model.meta["skeletalAttributes"]))

    def joints(x):
        t = theta.copy()
        t[chain] = x.reshape(-1, 3)
        world, _ = fw.joint_transforms(model, np.zeros(0), zero, t, np.zeros(3))
        return world[:, :3, 3] - world[0, :3, 3]

    def cost(x):
        p = joints(x)
        return sum(float(np.sum((p[ends[k]] - np.asarray(v)) ** 2)) for k, v in targets.items()) + 1e-4 * float(
            np.sum((x - start) ** 2))

    bounds = list(zip(lower[chain].ravel(), upper[chain].ravel()))
    result = minimize(cost, np.clip(start, lower[chain].ravel(), upper[chain].ravel()), method="L-BFGS-B",
                      bounds=bounds)
    theta[chain] = result.x.reshape(-1, 3)
    p = joints(result.x)
    return {k: float(np.linalg.norm(p[ends[k]] - np.asarray(v))) for k, v in targets.items()}


def pose(spec, rest_world, names, parents, mirror):
    """[J,3] XYZ Euler radians of one preset's spec."""
    theta = np.zeros((len(names), 3))
    spec = dict(spec)
    reach_targets = spec.pop("reach", None)
    for joint, per_side in spec.items():
        for side, turns in per_side.items():
            if side == "":
                j = names.index(joint)
                theta[j] = local_euler(j, turns, rest_world, parents)
                continue
            left = names.index(f"{joint}.L")
            angles = local_euler(left, turns, rest_world, parents)
            if side == "L":
                theta[left] = angles
            else:
                theta[mirror[left]] = angles * np.array([1.0, -1.0, -1.0])
    if reach_targets:
        lower, upper = _CONTEXT["lower"], _CONTEXT["upper"]
        chain = [names.index(f"{n}.L") for n in ARM_CHAIN]
        solved = {}
        for side, targets in reach_targets.items():
            trial = theta.copy()
            misses = reach(trial, targets, names, parents, lower, upper)
            print(f"  reach {side}: misses {', '.join(f'{k} {v * 1000:.0f} mm' for k, v in misses.items())}")
            solved[side] = trial[chain]
        theta[chain] = solved["L"]
        theta[mirror[chain]] = solved["R"] * np.array([1.0, -1.0, -1.0])
    return theta


def preview(model, theta, path):
    """Front and side stick figures of the posed skeleton (PNG)."""
    from PIL import Image, ImageDraw
    p = fw.identity_params(model)
    p["rotations"] = theta
    joints = fw.forward(model, p)["world"][:, :3, 3]
    image = Image.new("RGB", (400, 300), "white")
    draw = ImageDraw.Draw(image)
    for offset, axis, flip in ((100, 0, -1), (300, 2, 1)):
        for j, parent in enumerate(model.parents):
            if parent < 0:
                continue
            a, b = joints[j], joints[parent]
            draw.line([(offset + flip * 140 * a[axis], 150 - 140 * a[1]),
                       (offset + flip * 140 * b[axis], 150 - 140 * b[1])],
                      fill="red" if model.joint_names[j].endswith(".L") else "black", width=2)
    image.save(path)


def _key(name):
    """A joint name as a TypeScript object key (quoted only where it must be, as biome writes it)."""
    return name if name.isidentifier() else f"'{name}'"


def _number(value):
    """A number as biome writes it: no trailing .0."""
    return f"{value:g}" if value == int(value) else repr(float(value))


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--preview", type=Path, help="folder for a stick-figure PNG per preset")
    args = parser.parse_args()
    model = load_model(MODEL_DIR)
    names, parents = model.joint_names, model.parents
    mirror = np.array([j["mirror"] for j in model.meta["joints"]])
    world = dqs.rest_world(model)
    lower, upper = model.t["jointLimits.lower"], model.t["jointLimits.upper"]
    _CONTEXT.update(world=world, names=names, parents=parents, model=model, lower=lower, upper=upper)
    entries = []
    for key, (label, spec) in PRESETS.items():
        theta = pose(spec, world[:, :3, :3], names, parents, mirror)
        degrees = np.round(np.degrees(theta), 2) + 0.0  # + 0.0: no −0
        outside = np.argwhere((np.radians(degrees) < lower - 1e-7) | (np.radians(degrees) > upper + 1e-7))
        if len(outside):
            j, k = outside[0]
            raise SystemExit(f"preset {key}: {names[j]} axis {'xyz'[k]} = {degrees[j, k]}° is outside "
                             f"[{np.degrees(lower[j, k]):.2f}, {np.degrees(upper[j, k]):.2f}]°")
        rotations = {names[j]: degrees[j].tolist() for j in range(len(names)) if np.any(degrees[j] != 0)}
        entries.append({"id": key, "label": label, "degrees": rotations})
        if args.preview:
            args.preview.mkdir(parents=True, exist_ok=True)
            preview(model, np.radians(degrees), args.preview / f"{key}.png")
    body = ",\n".join(
        "  {\n"
        f"    id: '{e['id']}',\n    label: '{e['label']}',\n    degrees: {{"
        + "".join(f"\n      {_key(n)}: [{', '.join(_number(v) for v in vs)}]," for n, vs in e["degrees"].items())
        + ("\n    }," if e["degrees"] else "},") + "\n  }"
        for e in entries)
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(
        "// Generated by `tools/.venv/bin/python -m tools.clips.presets` from the anatomical table in\n"
        "// tools/clips/presets.py; do not edit by hand.\n"
        "import type { PosePreset } from './PosePreset';\n\n"
        "/** The pose presets: XYZ Euler degrees by joint name (joints not named stay at 0). */\n"
        f"export const PRESETS: readonly PosePreset[] = [\n{body},\n];\n")
    print(f"{len(entries)} presets → {OUT.relative_to(REPO)}")


if __name__ == "__main__":
    main()
