"""Draws docs/img/measurements.png: the template's landmarks and girth sections, from the reference.

    tools/.venv/bin/python -m tools.atlas_measure.figure [model_dir] [out.png]

Front view (x, y) with the landmarks, lengths and the three girth planes; top view (x, z) of each
plane's torso section (grey) and its convex hull (the girth, coloured). Pillow only.
"""
import sys
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw, ImageFont
from scipy.spatial import ConvexHull

from tools.atlas_ref import forward as fw
from tools.atlas_ref.io import load_model

from .reference import body_part, landmarks, measure, torso_loop, triangles

ROOT = Path(__file__).resolve().parents[2]
COLOURS = {"chest": (230, 120, 60), "waist": (80, 170, 90), "hip": (70, 130, 220)}
SCALE = 330  # pixels per metre


def main():
    model_dir = Path(sys.argv[1]) if len(sys.argv) > 1 else ROOT / "public/models/default"
    out = Path(sys.argv[2]) if len(sys.argv) > 2 else ROOT / "docs/img/measurements.png"
    model = load_model(model_dir)
    marks = landmarks(model)
    p = fw.identity_params(model)
    values = measure(model, p, marks)
    result = fw.forward(model, p)
    start, stop, faces = body_part(model)
    x = result["vertices"][start:stop]
    joints = result["world"][:, :3, 3]
    names = [j["name"] for j in model.meta["joints"]]
    tris = triangles(faces - start)
    floor = x[:, 1].min()
    width, height = 1200, 660
    img = Image.new("RGB", (width, height), (255, 255, 255))
    d = ImageDraw.Draw(img)
    font = ImageFont.load_default(size=15)
    ox, oy = 300, height - 40

    def front(pt):
        return (ox + pt[0] * SCALE, oy - (pt[1] - floor) * SCALE)

    # The mesh, back to front, flat grey shaded by the normal's z.
    v = x[tris]
    n = np.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True) + 1e-12
    for t in np.argsort(v[:, :, 2].mean(1)):
        if n[t, 2] <= 0:
            continue
        shade = int(150 + 90 * n[t, 2])
        d.polygon([front(q) for q in v[t]], fill=(shade, shade, shade))
    d.line([(40, oy), (560, oy)], fill=(0, 0, 0), width=2)
    d.text((44, oy + 6), "floor (lowest sole vertex)", fill=(0, 0, 0), font=font)
    top = x[:, 1].max()
    d.line([(90, oy), (90, oy - (top - floor) * SCALE)], fill=(0, 0, 0), width=2)
    d.text((20, oy - (top - floor) * SCALE / 2), f"stature\n{values['stature'] * 100:.1f} cm", fill=(0, 0, 0), font=font)
    crotch = x[marks["midline"]][np.argmin(x[marks["midline"], 1])]
    d.line([(520, oy), (520, front(crotch)[1])], fill=(120, 0, 120), width=2)
    d.line([front(crotch), (520, front(crotch)[1])], fill=(120, 0, 120), width=1)
    d.text((440, oy - (crotch[1] - floor) * SCALE / 2), f"inseam\n{values['inseam'] * 100:.1f} cm", fill=(120, 0, 120), font=font)
    for key, colour in COLOURS.items():
        h = values["heights"][key] + floor
        loop = torso_loop(x, tris, joints, names, h)
        y = oy - values["heights"][key] * SCALE
        d.line([(ox + loop[:, 0].min() * SCALE, y), (ox + loop[:, 0].max() * SCALE, y)], fill=colour, width=3)
        d.text((ox + 0.2 * SCALE, y - 9), f"{key} {values[key + 'Girth'] * 100:.1f} cm", fill=colour, font=font)
    a = [x[i] for i in marks["acromion"]]
    d.line([front(a[0]), front(a[1])], fill=(200, 0, 0), width=2)
    for q in a:
        fx, fy = front(q)
        d.ellipse([fx - 4, fy - 4, fx + 4, fy + 4], fill=(200, 0, 0))
    d.text((ox - 75, front(a[0])[1] - 40), f"shoulder width {values['shoulderWidth'] * 100:.1f} cm",
           fill=(200, 0, 0), font=font)
    for s in "LR":
        chain = [joints[names.index(f"{j}.{s}")] for j in ("upperarm01", "lowerarm01", "wrist")]
        chain.append(x[marks["fingertips"][s]])
        d.line([front(q) for q in chain], fill=(0, 90, 200), width=2)
        for q in chain:
            fx, fy = front(q)
            d.ellipse([fx - 3, fy - 3, fx + 3, fy + 3], fill=(0, 90, 200))
    g = [joints[names.index(f"upperarm01.{s}")] for s in "LR"]
    d.line([front(g[0]), front(g[1])], fill=(0, 90, 200), width=1)
    d.text((490, 280), f"arm span {values['armSpan'] * 100:.1f} cm\n"
           "(shoulder joints, elbows,\nwrists, middle fingertips)", fill=(0, 90, 200), font=font)
    # Top views of the sections.
    for k, (key, colour) in enumerate(COLOURS.items()):
        cx, cy = 800 + (k % 2) * 240, 170 + (k // 2) * 250
        h = values["heights"][key] + floor
        loop = torso_loop(x, tris, joints, names, h)
        hull = loop[ConvexHull(loop).vertices]
        pts = [(cx + q[0] * SCALE * 1.2, cy + q[1] * SCALE * 1.2) for q in loop]
        d.polygon(pts, fill=(215, 215, 215))
        d.line([(cx + q[0] * SCALE * 1.2, cy + q[1] * SCALE * 1.2) for q in np.vstack([hull, hull[:1]])],
               fill=colour, width=2)
        d.text((cx - 80, cy - 100), f"{key}, {values['heights'][key] * 100:.1f} cm up\n"
               f"hull {values[key + 'Girth'] * 100:.1f} cm", fill=colour, font=font)
    d.text((690, 20), "Torso sections from above (front down):\ngrey the section, coloured its convex hull",
           fill=(0, 0, 0), font=font)
    d.text((690, 600), "Template (mean) body, rest pose; tools/atlas_measure/figure.py", fill=(90, 90, 90), font=font)
    img.save(out, optimize=True)
    print(out, img.size)


if __name__ == "__main__":
    main()
