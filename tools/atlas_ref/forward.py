"""The forward model as pure stages, one per equation (paper eq. 1-2, supplement §C).

    X̃ = X̄ + Σ β^s_n S_n + Σ β^f_n F_n + B^p(θ)              (eq. 1; B^p when the model has it)
    B^p = Σ_g φ(A_j) ⊙ (P_j h_g),  h_g = W2 relu(W1 x_g + b1) + b2   (paper §3.3, sparse non-linear)
    ℓ = σ ⊕ t = Σ β^k_n K_n + δℓ                             (skeleton blend shape + direct edits)
    L_j = [ 2^σ(j) R(θ_j) R(θ̄_j) | t̄_j + Σ_{e: joint e = j} ℓ_{a(e)} d_e (+ τ at the root) ]
    T_j = Π_{a ∈ K(j)} L_a        G_j = T_j(θ, ℓ) · T_j(0, 0)^-1
    x_i = Σ_k ω_ik G_{j_ik} x̃_i                              (LBS, up to 8 influences)

Shapes: V vertices, J joints, A = 76 attributes. Matrices are [..., 4, 4] acting on column
vectors (the files store them column-major; numpy here is row-major, M[row, col]).
"""
import numpy as np

from tools.atlas_build.rotations import euler_xyz_to_matrix

# What the joints are computed from, besides model.json's skeletalAttributes and the parameters
# skeleton, attributes, rotations and translation: the template skeleton. No surface tensor.
SKELETON_TENSORS = ("skeleton.parents", "skeleton.restRotations", "skeleton.restOffsets", "skeleton.basis",
                    "attributes.joint", "attributes.lengthStart", "attributes.lengthJoints",
                    "attributes.lengthDirections")


def identity_params(model):
    """Zero parameters: the template in its rest pose."""
    meta = model.meta
    return {
        "surface": np.zeros(meta["shapeComponents"]),
        "skeleton": np.zeros(meta["skeletonComponents"]),
        "attribute_offsets": np.zeros(len(meta["skeletalAttributes"])),
        "expression": np.zeros(len(meta["expressions"])),
        "rotations": np.zeros((len(meta["joints"]), 3)),
        "translation": np.zeros(3),
    }


def rest_vertices(model, surface, expression):
    """Eq. 1: X̃ [V,3] from surface β^s [<=S] and expression β^f [E] coefficients."""
    t = model.t
    basis = t["shape.basis"][: len(surface)]
    x = t["template.vertices"] + np.tensordot(surface, basis, axes=1)
    idx = t["expression.vertexIndices"].astype(np.int64)
    x[idx] += np.tensordot(expression, t["expression.basis"], axes=1)
    return x


def pose_features(rotations):
    """[J,6] R_6d(θ_j) − R_6d(0): first two columns of R(θ_j) (R00, R10, R20, R01, R11, R21) minus I's."""
    r = euler_xyz_to_matrix(rotations)
    return np.concatenate([r[:, :, 0], r[:, :, 1]], axis=1) - np.array([1.0, 0, 0, 0, 1, 0])


def pose_correctives(model, rotations):
    """[V,3] B^p(θ) from the ``poseCorrectives.*`` tensors (layout: docs/model-format.md); zeros when the
    model has none. Loops over the groups literally, as the formula reads."""
    t = model.t
    out = np.zeros_like(t["template.vertices"])
    if "poseCorrectives.P" not in t:
        return out
    feats = pose_features(rotations)
    js, gj = t["poseCorrectives.groupJointStart"].astype(np.int64), t["poseCorrectives.groupJoints"].astype(np.int64)
    vs, gv = t["poseCorrectives.groupVertexStart"].astype(np.int64), t["poseCorrectives.groupVertices"].astype(np.int64)
    b1, w2, b2, p = t["poseCorrectives.b1"], t["poseCorrectives.w2"], t["poseCorrectives.b2"], t["poseCorrectives.P"]
    hidden = b1.shape[1]
    for g in range(len(b1)):
        x = feats[gj[js[g]:js[g + 1]]].reshape(-1)
        w1 = t["poseCorrectives.w1"][hidden * 6 * js[g]: hidden * 6 * js[g + 1]].reshape(hidden, -1)
        h = w2[g] @ np.maximum(w1 @ x + b1[g], 0.0) + b2[g]
        out[gv[vs[g]:vs[g + 1]]] += p[vs[g]:vs[g + 1]] @ h
    return out


def skeletal_attributes(model, skeleton, attributes):
    """ℓ [A] = K^T β^k + δℓ: skeleton PCA coefficients [<=16] plus direct attribute edits."""
    return skeleton @ model.t["skeleton.basis"][: len(skeleton)] + attributes


def local_transforms(model, ell, rotations, translation):
    """[J,4,4] per-joint local matrices L_a of supplement §C."""
    t = model.t
    joints = len(model.parents)
    scale = np.zeros(joints)
    offset = t["skeleton.restOffsets"].copy()
    is_scale = np.array([a["kind"] == "scale" for a in model.meta["skeletalAttributes"]])
    joint_of = t["attributes.joint"].astype(np.int64)
    np.add.at(scale, joint_of[is_scale], ell[is_scale])
    # A bone length moves every joint its entries name (both halves of a segment split by a twist joint).
    start = t["attributes.lengthStart"].astype(np.int64)
    entry_attribute = np.repeat(np.arange(len(ell)), np.diff(start))
    moved = t["attributes.lengthJoints"].astype(np.int64)
    np.add.at(offset, moved, ell[entry_attribute, None] * t["attributes.lengthDirections"])
    offset[0] += translation
    rot = euler_xyz_to_matrix(rotations) @ euler_xyz_to_matrix(t["skeleton.restRotations"])
    local = np.zeros((joints, 4, 4))
    local[:, :3, :3] = (2.0 ** scale)[:, None, None] * rot
    local[:, :3, 3] = offset
    local[:, 3, 3] = 1.0
    return local


def forward_kinematics(parents, local):
    """[J,4,4] world transforms T_j = T_parent · L_j (parents precede children)."""
    world = np.empty_like(local)
    for j, p in enumerate(parents):
        world[j] = local[j] if p < 0 else world[p] @ local[j]
    return world


def joint_transforms(model, skeleton, attributes, rotations, translation):
    """Joint world transforms T_j(θ, ℓ) and the rest ones T_j(0, 0), both [J,4,4], from the template
    skeleton (``SKELETON_TENSORS``), the skeletal coefficients [<=16] and attribute edits [A] and the
    pose only: the surface is no input, so it never moves a joint (paper §3: decoupled by construction)."""
    ell = skeletal_attributes(model, skeleton, attributes)
    joints = len(model.parents)
    rest = local_transforms(model, np.zeros_like(ell), np.zeros((joints, 3)), np.zeros(3))
    return (forward_kinematics(model.parents, local_transforms(model, ell, rotations, translation)),
            forward_kinematics(model.parents, rest))


def skinning_transforms(world, rest_world):
    """[J,4,4] G_j = T_j · T_j(0)^-1: maps template (rest, unscaled) space to posed space."""
    return world @ np.linalg.inv(rest_world)


def linear_blend_skinning(vertices, indices, weights, transforms):
    """Posed [V,3] vertices: x_i = Σ_k w_ik G_{idx_ik} x̃_i."""
    blended = np.einsum("vk,vkab->vab", weights, transforms[indices.astype(np.int64)])
    return np.einsum("vab,vb->va", blended[:, :3, :3], vertices) + blended[:, :3, 3]


def keypoints(model, name, joints, vertices):
    """[K,3] keypoints of set ``name``: sparse rows over the points [joints (J); vertices (V)]."""
    t = model.t
    points = np.concatenate([joints, vertices])
    indptr = t[f"keypoints.{name}.indptr"].astype(np.int64)
    idx = t[f"keypoints.{name}.indices"].astype(np.int64)
    w = t[f"keypoints.{name}.weights"]
    rows = np.repeat(np.arange(len(indptr) - 1), np.diff(indptr))
    out = np.zeros((len(indptr) - 1, 3))
    np.add.at(out, rows, w[:, None] * points[idx])
    return out


def forward(model, params):
    """Chain the stages. Returns posed vertices [V,3], joint world transforms [J,4,4] and
    skinning transforms [J,4,4]."""
    x_rest = rest_vertices(model, params["surface"], params["expression"]) + pose_correctives(model, params["rotations"])
    world, rest_world = joint_transforms(model, params["skeleton"], params["attribute_offsets"], params["rotations"],
                                         params["translation"])
    g = skinning_transforms(world, rest_world)
    x = linear_blend_skinning(x_rest, model.t["skin.indices"], model.t["skin.weights"], g)
    return {"vertices": x, "world": world, "skinning": g, "restVertices": x_rest}
