"""A small painter's-algorithm renderer (numpy + Pillow) for the model card's pictures:
orthographic views, Lambert shading of each quad, optional skeleton and point overlays."""
import numpy as np
from PIL import Image, ImageDraw

SUPERSAMPLE = 3
LIGHT = np.array([0.35, 0.5, 0.8]) / np.linalg.norm([0.35, 0.5, 0.8])
VIEWS = {"front": np.eye(3), "side": np.array([[0.0, 0, -1], [0, 1, 0], [1, 0, 0]])}


def _project(points, view, box, size):
    """Orthographic pixel coordinates [N,2] and depth [N] of world points (camera on +Z)."""
    p = points @ VIEWS[view].T
    (x0, y0), span = box
    scale = size * SUPERSAMPLE / span
    px = (p[:, 0] - x0) * scale + size * SUPERSAMPLE / 2
    py = (y0 - p[:, 1]) * scale + size * SUPERSAMPLE / 2
    return np.stack([px, py], axis=1), p[:, 2]


def frame_box(vertices, view, margin=1.08):
    """Centre and span that fit ``vertices`` in a square picture."""
    p = vertices @ VIEWS[view].T
    lo, hi = p[:, :2].min(0), p[:, :2].max(0)
    return (0.5 * (lo + hi)), float((hi - lo).max() * margin)


def render(vertices, faces, view="front", size=480, box=None, base_color=(205, 180, 160),
           face_colors=None, bones=None, points=None, background=(255, 255, 255)):
    """PIL image of a quad mesh. ``bones``: [(p0, p1, rgb)] lines; ``points``: [(p, rgb)]."""
    box = box or frame_box(vertices, view)
    xy, depth = _project(vertices, view, box, size)
    corners = vertices[faces]
    normal = np.cross(corners[:, 2] - corners[:, 0], corners[:, 3] - corners[:, 1])
    normal /= np.maximum(np.linalg.norm(normal, axis=1, keepdims=True), 1e-12)
    normal = normal @ VIEWS[view].T
    facing = normal[:, 2] > 0
    shade = 0.25 + 0.75 * np.clip(normal @ LIGHT, 0, 1)
    colors = np.asarray(base_color, float)[None] if face_colors is None else np.asarray(face_colors, float)
    rgb = np.clip(np.broadcast_to(colors, (len(faces), 3)) * shade[:, None], 0, 255).astype(np.uint8)
    order = np.argsort(depth[faces].mean(axis=1))
    image = Image.new("RGB", (size * SUPERSAMPLE,) * 2, background)
    draw = ImageDraw.Draw(image)
    for f in order[facing[order]]:
        draw.polygon([tuple(xy[i]) for i in faces[f]], fill=tuple(rgb[f]))
    for p0, p1, color in bones or []:
        (a, b), _ = _project(np.array([p0, p1]), view, box, size)
        draw.line([tuple(a), tuple(b)], fill=tuple(color), width=2 * SUPERSAMPLE)
    for p, color in points or []:
        (c,), _ = _project(np.array([p]), view, box, size)
        r = 1.5 * SUPERSAMPLE
        draw.ellipse([c[0] - r, c[1] - r, c[0] + r, c[1] + r], fill=tuple(color))
    return image.resize((size, size), Image.LANCZOS)


def side_by_side(images, labels=None):
    """Concatenate pictures horizontally (labels are drawn at the top-left of each)."""
    w, h = images[0].size
    sheet = Image.new("RGB", (w * len(images), h), (255, 255, 255))
    draw = ImageDraw.Draw(sheet)
    for i, im in enumerate(images):
        sheet.paste(im, (i * w, 0))
        if labels:
            draw.text((i * w + 6, 4), labels[i], fill=(40, 40, 40))
    return sheet
