"""Pictures for the model card: the template, and ± each of the first skeleton and surface
components (as in the paper's supplement), rendered with ``render.py``."""
import numpy as np

from tools.atlas_ref import forward as fw

from .render import frame_box, render, side_by_side

SIGMAS = 2.5
BODY_COLOR = (205, 180, 160)


def _bones(model, world, reference=None):
    """Bone segments coloured red where longer than in ``reference``, blue where shorter."""
    parents = model.parents
    out = []
    for j in range(1, len(parents)):
        a, b = world[parents[j], :3, 3], world[j, :3, 3]
        color = (40, 90, 200) if reference is None else (120, 120, 120)
        if reference is not None:
            change = np.linalg.norm(b - a) - np.linalg.norm(reference[j, :3, 3] - reference[parents[j], :3, 3])
            if abs(change) > 1e-4:
                color = (215, 40, 40) if change > 0 else (40, 80, 220)
        out.append((a, b, color))
    return out


def template_picture(model, path):
    out = fw.forward(model, fw.identity_params(model))
    x, faces = out["vertices"], model.t["mesh.faces"].astype(np.int64)
    views = [render(x, faces, v, bones=_bones(model, out["world"])) for v in ("front", "side")]
    plain = [render(x, faces, v) for v in ("front", "side")]
    side_by_side(plain + views, ["front", "side", "front, skeleton", "side, skeleton"]).save(path)


def component_picture(model, kind, component, path):
    """Template at -SIGMAS, 0, +SIGMAS along one component (kind "skeleton" or "surface")."""
    faces = model.t["mesh.faces"].astype(np.int64)
    zero = fw.forward(model, fw.identity_params(model))
    frames = []
    for value in (-SIGMAS, SIGMAS):
        p = fw.identity_params(model)
        p[kind][component] = value
        frames.append(fw.forward(model, p))
    box = frame_box(np.concatenate([f["vertices"] for f in frames]), "front")
    side_box = frame_box(np.concatenate([f["vertices"] for f in frames]), "side")
    images, labels = [], []
    for value, out in zip((-SIGMAS, SIGMAS), frames):
        bones = _bones(model, out["world"], zero["world"]) if kind == "skeleton" else None
        images += [render(out["vertices"], faces, "front", box=box, bones=bones, size=360),
                   render(out["vertices"], faces, "side", box=side_box, bones=bones, size=360)]
        labels += [f"{kind} component {component + 1}: {value:+.1f}", ""]
    side_by_side(images, labels).save(path)


def keypoint_picture(model, path):
    """The keypoint regressors on the template: whole body, face close-up, left hand."""
    out = fw.forward(model, fw.identity_params(model))
    x, faces = out["vertices"], model.t["mesh.faces"].astype(np.int64)
    joints = out["world"][:, :3, 3]
    colors = {"body": (30, 150, 40), "face": (215, 40, 40), "leftHand": (40, 80, 220), "rightHand": (40, 80, 220)}
    points = [(p, colors[name]) for name in colors for p in fw.keypoints(model, name, joints, x)]
    body = x[: model.meta["mesh"]["parts"][0]["vertexCount"]]
    head = body[body[:, 1] > body[:, 1].max() - 0.25]
    hand = body[body[:, 0] > body[:, 0].max() - 0.2]
    images = [render(x, faces, "front", points=points, size=420),
              render(x, faces, "front", box=frame_box(head, "front"), points=points, size=420),
              render(x, faces, "front", box=frame_box(hand, "front"), points=points, size=420)]
    side_by_side(images, ["body (green)", "face (red)", "left hand (blue)"]).save(path)
