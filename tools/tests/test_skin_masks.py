"""The viewer's skin region masks (public/assets/skin/, tools/build_skin_masks.py) against the committed
model's UVs, read as src/scene/skinMaterial.ts reads them: image row 0 at uv v = 1, i.e. a texel of uv
(u, v) at column u·W, row (1 − v)·H (three.js's flipY on upload). Each region must fall where the body
has it, found without the masks: face landmarks, skin weights, the mirror map, the mesh's texture
islands. Masks read mirrored in v (the cause of the cheek blotch and of the specks on the neck and
back) fail every one of these; the figures with them are beside each bound."""
import numpy as np
import pytest
from PIL import Image
from scipy.ndimage import map_coordinates
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from tools.atlas_ref import forward as fw
from tools.tests.conftest import REPO

SKIN = REPO / "public" / "assets" / "skin"
REGIONS = ["lips", "fingernails", "toenails", "aureolae", "eyelids", "ears", "face", "mouth"]


@pytest.fixture(scope="module")
def body(model):
    """Body faces [F,4], their corner uvs [F,4,2], rest vertices, face centres and face landmarks."""
    part = next(p for p in model.meta["mesh"]["parts"] if p["name"] == "body")
    faces = model.t["mesh.faces"][part["faceStart"]:part["faceStart"] + part["faceCount"]].astype(np.int64)
    face_uvs = model.t["mesh.faceUvs"][part["faceStart"]:part["faceStart"] + part["faceCount"]].astype(np.int64)
    params = fw.identity_params(model)
    out = fw.forward(model, params)
    joints = out["world"][:, :3, 3]
    names = model.meta["keypoints"]["face"]["names"]
    marks = dict(zip(names, fw.keypoints(model, "face", joints, out["vertices"])))
    return {
        "faces": faces,
        "face_uvs": face_uvs,
        "corner_uv": model.t["mesh.uvs"][face_uvs],
        "vertices": out["vertices"],
        "centres": out["vertices"][faces].mean(axis=1),
        "marks": marks,
    }


def read_mask(name):
    return np.asarray(Image.open(SKIN / f"{name}.png").convert("L"), dtype=np.float64) / 255.0


def sample(mask, uv):
    """Bilinear texel values [N] at uvs [N,2], texel centres at half-integers as on the GPU."""
    h, w = mask.shape
    rows = (1.0 - uv[:, 1]) * h - 0.5
    cols = uv[:, 0] * w - 0.5
    return map_coordinates(mask, [rows, cols], order=1, mode="nearest")


def face_values(mask, corner_uv):
    """[F,5] the mask at each face's four corners and its uv centre."""
    points = np.concatenate([corner_uv, corner_uv.mean(axis=1, keepdims=True)], axis=1)
    return sample(mask, points.reshape(-1, 2)).reshape(len(corner_uv), 5)


def dominant_joint(model, vertex_ids):
    """Name of the joint with the largest summed skin weight over ``vertex_ids``."""
    idx = model.t["skin.indices"][vertex_ids].astype(np.int64).ravel()
    w = model.t["skin.weights"][vertex_ids].ravel()
    return model.joint_names[int(np.argmax(np.bincount(idx, weights=w, minlength=len(model.joint_names))))]


def uv_islands(face_uvs, n_uvs):
    """[F] texture island of each face: faces joined where they share a uv index."""
    f = len(face_uvs)
    rows = np.repeat(np.arange(f), 4)
    graph = coo_matrix((np.ones(rows.size), (rows, face_uvs.ravel() + f)), shape=(f + n_uvs, f + n_uvs))
    return connected_components(graph, directed=False)[1][:f]


def test_every_region_has_a_mask_of_one_size():
    sizes = {Image.open(SKIN / f"{name}.png").size for name in REGIONS}
    assert sizes == {(1024, 1024)}


def test_lips_tint_lies_between_the_mouth_landmarks(body):
    lips = face_values(read_mask("lips"), body["corner_uv"]).mean(axis=1)
    on = body["centres"][lips > 0.5]
    m = body["marks"]
    half_width = abs(m["mouthCornerLeft"][0] - m["mouthCornerRight"][0]) / 2
    centre = (m["upperLipInner"] + m["lowerLipInner"]) / 2
    # Measured: 245 faces, the outermost 3.7 mm inside the mouth corners, all within 15 mm of the
    # lips' parting vertically, their mean x 0.47 mm off the parting. Mirrored in v: 99 faces, 15 mm
    # beyond the left corner, mean x +25 mm (the blotch on the left cheek).
    assert len(on) > 150
    assert np.abs(on[:, 0] - centre[0]).max() < half_width + 0.003
    assert np.abs(on[:, 1] - centre[1]).max() < 0.025
    assert abs(on[:, 0].mean() - centre[0]) < 0.002


def test_face_masks_are_mirror_symmetric(model, body):
    # Face f's mirror image is the face on the mirrored vertices (the template is symmetric). The
    # face's texture island is laid out across v, so masks read mirrored in v swap its sides.
    mirror = model.t["mesh.mirror"].astype(np.int64)
    key = {tuple(sorted(q)): i for i, q in enumerate(body["faces"].tolist())}
    twin = np.array([key[tuple(sorted(mirror[q]))] for q in body["faces"].tolist()])
    for name in ["lips", "eyelids", "ears", "face", "mouth"]:
        value = face_values(read_mask(name), body["corner_uv"]).mean(axis=1)
        present = (value > 0.05) | (value[twin] > 0.05)
        # Measured, mean |difference| over the faces where either side has the region: lips 0.031,
        # eyelids 0.014, ears 0.009, face 0.004, mouth 0.001 (the masks are painted by hand).
        # Mirrored in v: lips 0.79, eyelids 0.31, ears 0.64, face 0.26, mouth on no face.
        assert present.sum() > 100, name
        assert np.abs(value - value[twin])[present].mean() < 0.1, name


def test_nails_lie_on_the_last_phalanges(model, body):
    for name, joint in [("fingernails", "finger"), ("toenails", "toes")]:
        value = face_values(read_mask(name), body["corner_uv"]).mean(axis=1)
        on = np.nonzero(value > 0.5)[0]
        # Measured: 138 finger faces, each skinned mostly to a finger's third phalanx, 72 toe faces
        # to the toes. Mirrored in v: none above 0.5 (the nails' texels fall on the neck and back).
        assert len(on) > 20, name
        owners = {dominant_joint(model, body["faces"][f]) for f in on}
        assert all(o.startswith(joint) and (joint == "toes" or o.split(".")[0].endswith("-3")) for o in owners), owners


def test_neck_and_back_carry_no_region(model, body):
    # Faces skinned mostly to the spine, neck or clavicles and facing backwards (the nape, upper
    # back and shoulders, away from the face's mask that fades onto the throat).
    faces = body["faces"]
    x = body["vertices"]
    normals = np.cross(x[faces[:, 1]] - x[faces[:, 0]], x[faces[:, 3]] - x[faces[:, 0]])
    owners = np.array([dominant_joint(model, q) for q in faces])
    back = np.isin(owners, ["spine01", "spine02", "spine03", "spine04", "neck01", "neck02", "neck03",
                            "clavicle.L", "clavicle.R"]) & (normals[:, 2] < 0)
    assert back.sum() > 300
    for name in REGIONS:
        worst = face_values(read_mask(name), body["corner_uv"][back]).max()
        # Measured: 0 for every mask (660 faces). Mirrored in v: fingernails 0.97.
        assert worst < 0.05, name


def test_mouth_mask_covers_the_mouth_pocket_and_nothing_else(model, body):
    # The pocket is the texture island that closes the mouth behind the lips: the one holding the
    # face a ray from the lips' parting, going back into the head, meets first.
    islands = uv_islands(body["face_uvs"], len(model.t["mesh.uvs"]))
    m = body["marks"]
    start = (m["upperLipInner"] + m["lowerLipInner"]) / 2 - np.array([0.0, 0.0, 0.003])
    pocket = islands == islands[first_hit(body["vertices"], body["faces"], start, np.array([0.0, 0.0, -1.0]))]
    mouth = face_values(read_mask("mouth"), body["corner_uv"])
    # Measured: 398 faces, all behind the lips; the mask 0.77 at least at their corners (where the
    # pocket meets the lips) and 0.98 at their centres, 0.004 at most on any other face. Mirrored
    # in v: 0 on some pocket faces.
    assert 200 < pocket.sum() < 1000
    assert np.all(body["centres"][pocket, 2] < m["upperLipInner"][2])
    assert mouth[pocket].min() > 0.6 and mouth[pocket][:, 4].min() > 0.9
    assert mouth[~pocket].max() < 0.02


def first_hit(vertices, faces, origin, direction):
    """Index of the quad (split as the viewer splits it: (a,b,c), (a,c,d)) a ray meets first."""
    tris = np.concatenate([faces[:, [0, 1, 2]], faces[:, [0, 2, 3]]])
    owner = np.concatenate([np.arange(len(faces))] * 2)
    a = vertices[tris[:, 0]]
    e1 = vertices[tris[:, 1]] - a
    e2 = vertices[tris[:, 2]] - a
    p = np.cross(direction, e2)
    det = (e1 * p).sum(axis=1)
    ok = np.abs(det) > 1e-15
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = origin - a
    u = (s * p).sum(axis=1) * inv
    q = np.cross(s, e1)
    v = (q * direction).sum(axis=1) * inv
    t = (e2 * q).sum(axis=1) * inv
    hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
    assert hit.any(), "the ray meets no face"
    return int(owner[np.nonzero(hit)[0][np.argmin(t[hit])]])
