"""The build, stage by stage: sample bodies -> template skeleton and fits -> inverse LBS ->
PCA bases -> expressions and keypoints. ``run`` returns everything the writer stores.

``BuildConfig.surface_off_skeleton`` (on by default since format version 2): before the surface PCA, the
residuals lose their part in the span of the skeletal attributes' vertex fields and of the stature
extents (``decouple``), and their crotch, acromion and fingertip coordinates are held (``landmarks``), so that no
surface component does what a skeleton edit does. It costs reconstruction: the build logs the held-out
residuals' error either way."""
import time
from dataclasses import dataclass

import numpy as np

from . import attributes as at
from . import decouple, landmarks, ranges
from . import keypoints as kp
from . import makehuman as mh
from . import skeleton as sk
from . import skinning
from .bodies import BodySampler
from .expressions import EXPRESSION_NAMES, expression_basis
from .fitting import fit_skeleton, residual_weights
from .kinematics import rest_world, skinning_transforms, unskin
from .pca import pca
from .sources import unpacked_root
from .writer import attribute_ranges
from .template import build_template_rig

CHUNK = 200


@dataclass
class BuildConfig:
    bodies: int = 2000
    test_bodies: int = 200
    seed: int = 20250613
    surface_components: int = 128
    skeleton_components: int = 16
    surface_off_skeleton: bool = True
    combined_fold_caps: bool = True


def mesh_layout(base, groups):
    """Model vertex i -> hm08 vertex: the body (0..13379), then the left and right eyeballs."""
    eyes = [groups[g] for g in mh.EYE_GROUPS]
    model_to_full = np.concatenate([np.arange(mh.BODY_VERTEX_COUNT)] + eyes)
    full_to_model = np.full(mh.FULL_VERTEX_COUNT, -1)
    full_to_model[model_to_full] = np.arange(len(model_to_full))
    faces = [base.group_faces["body"]] + [full_to_model[base.group_faces[g]] for g in mh.EYE_GROUPS]
    uv_faces = [base.group_face_uvs["body"]] + [base.group_face_uvs[g] for g in mh.EYE_GROUPS]
    return model_to_full, full_to_model, np.concatenate(faces), np.concatenate(uv_faces)


def sample_bodies(sampler, points, model_to_full, rng, count, log):
    """Posed (A-pose) model vertices [N,V,3] float32, rig heads and tails [N,J,3]."""
    phen, macro_w, local_w = sampler.draw_parameters(rng, count)
    sampler.prepare(macro_w)
    posed = np.empty((count, len(model_to_full), 3), dtype=np.float32)
    heads = np.empty((count, len(points.head), 3))
    tails = np.empty_like(heads)
    for i in range(0, count, CHUNK):
        full = sampler.vertices(macro_w[i : i + CHUNK], local_w[i : i + CHUNK])
        posed[i : i + CHUNK] = full[:, model_to_full]
        heads[i : i + CHUNK] = sk.regress(points.head, full)
        tails[i : i + CHUNK] = sk.regress(points.tail, full)
    log(f"  sampled {count} bodies; heights {np.ptp(posed[:, :mh.BODY_VERTEX_COUNT, 1], axis=1).min():.2f}"
        f"-{np.ptp(posed[:, :mh.BODY_VERTEX_COUNT, 1], axis=1).max():.2f} m")
    return phen, posed, heads, tails


def unpose(rig, skin_idx, skin_w, fit, posed):
    """Inverse LBS of each body onto the template skeleton: its soft-tissue rest shape."""
    ell, theta, tau = fit[:3]
    rest = np.empty(posed.shape, dtype=np.float64)
    for i in range(0, len(posed), CHUNK):
        g = skinning_transforms(rig, ell[i : i + CHUNK], theta[i : i + CHUNK], tau[i : i + CHUNK])
        rest[i : i + CHUNK] = unskin(skin_idx, skin_w, g, posed[i : i + CHUNK].astype(np.float64))
    return rest


def mirror_vertices(x, vertex_mirror):
    return x[..., vertex_mirror, :] * np.array([-1.0, 1.0, 1.0])


def log_reconstruction(template, basis, rest_test, span, log):
    """Held-out residuals' reconstruction by the surface basis alone (the skeleton as the joint fit left it),
    and with a span removed, of their part outside it (what the basis is meant to model)."""
    error = decouple.reconstruction_error(template, basis, rest_test, mh.BODY_VERTEX_COUNT)
    line = f"  held-out residuals reconstructed by {len(basis)} surface components: mean {error * 1e3:.3f} mm"
    if span is not None:
        rows = template.reshape(-1) + span.remove(rest_test.reshape(len(rest_test), -1) - template.reshape(-1))
        outside = decouple.reconstruction_error(template, basis, rows.reshape(rest_test.shape), mh.BODY_VERTEX_COUNT)
        line += f"; their part outside the skeleton's span: {outside * 1e3:.3f} mm"
    log(line)


def run(config, log=print):
    start = time.time()
    root = unpacked_root()
    base, groups = mh.load_base_mesh(root), mh.load_vertex_groups(root)
    model_to_full, full_to_model, faces, face_uvs = mesh_layout(base, groups)
    names = [n for n, _ in sk.joint_table()]
    index = {n: i for i, n in enumerate(names)}
    parents = np.array([-1 if p is None else index[p] for _, p in sk.joint_table()])
    table = at.attribute_table()
    points = sk.rig_points(mh.load_rig(root), groups, names)
    vertex_mirror = full_to_model[mh.load_mirror(root)[model_to_full]]

    log("stage 1/5: sampling bodies")
    sampler = BodySampler(root)
    rng = np.random.default_rng(config.seed)
    total = config.bodies + config.test_bodies
    phen, posed, heads, tails = sample_bodies(sampler, points, model_to_full, rng, total, log)
    train = slice(0, config.bodies)
    test = slice(config.bodies, total)

    log("stage 2/5: template skeleton and skeletal fits")
    rig, train_fit = build_template_rig(names, parents, points, heads[train], tails[train], table, log)
    test_fit = fit_skeleton(rig, heads[test], residual_weights(names))

    dense = skinning.dense_weights(mh.load_rig(root), mh.load_weights(root), names, model_to_full)
    eye_start = mh.BODY_VERTEX_COUNT
    eye_count = len(groups[mh.EYE_GROUPS[0]])
    dense = skinning.rigid_rows(dense, np.arange(eye_start, eye_start + eye_count), index["eye.L"])
    dense = skinning.rigid_rows(dense, np.arange(eye_start + eye_count, eye_start + 2 * eye_count), index["eye.R"])
    joint_mirror = np.array([index[sk.mirror_name(n)] for n in names])
    # Smoothed where a slider range would fold the skin, on MakeHuman's base mesh (the template is
    # only known after inverse skinning, which needs the weights); the caps below use the template.
    lo, hi = attribute_ranges(table, rig, train_fit[0])
    normalised = dense / dense.sum(1, keepdims=True)
    skin_source, rounds = ranges.smooth_where_folding(rig, base.vertices[model_to_full], faces, normalised,
                                                      vertex_mirror, mh.BODY_VERTEX_COUNT, lo, hi)
    log(f"  skin weights smoothed where a range folds: {int((rounds > 0).sum())} attributes, "
        f"{int((np.abs(skin_source - normalised).sum(1) > 1e-6).sum())} vertices")
    skin_idx, skin_w, lost = skinning.mirror_consistent(skin_source, vertex_mirror, joint_mirror, base.vertices[model_to_full, 0])

    log("stage 3/5: inverse skinning onto the template skeleton")
    rest_train = unpose(rig, skin_idx, skin_w, train_fit, posed[train])
    rest_test = unpose(rig, skin_idx, skin_w, test_fit, posed[test])

    log("stage 4/5: PCA bases (training bodies and their mirror images)")
    surface = np.concatenate([rest_train, mirror_vertices(rest_train, vertex_mirror)])
    surface = surface.reshape(len(surface), -1)
    span = None
    if config.surface_off_skeleton:
        mean = surface.mean(0).reshape(-1, 3)
        span = decouple.skeleton_span(rig, skin_idx, skin_w, mean, mh.BODY_VERTEX_COUNT, faces)
        world = rest_world(rig)
        shoulders = world[[index["upperarm01.L"], index["upperarm01.R"]], :3, 3]
        dominant = skin_idx[np.arange(len(skin_idx)), np.argmax(skin_w, axis=1)]
        tips = [landmarks.fingertip_vertex(mean, dominant, index[f"finger3-3.{s}"], world[index[f"wrist.{s}"], :3, 3],
                                           mh.BODY_VERTEX_COUNT) for s in "LR"]
        held = landmarks.landmark_coordinates(mean, vertex_mirror, mh.BODY_VERTEX_COUNT, shoulders, tips)
        hold = landmarks.LandmarkHold.of(mean, held, mh.BODY_VERTEX_COUNT, span)
        surface, removed = decouple.soft_tissue_only(surface, span, hold)
        log(f"  surface off the skeleton: {100 * removed:.1f} % of the residuals' variance lay in the span of "
            f"the attribute fields and stature extents (rank {span.rank}) and is removed; {len(held)} landmark "
            f"coordinates (crotch, acromions, fingertips) held")
    template, surface_basis, surface_ratio = pca(surface, config.surface_components)
    log_reconstruction(template.reshape(-1, 3), surface_basis.reshape(len(surface_basis), -1, 3), rest_test, span, log)
    attr_mirror = at.attribute_mirror(table)
    ell_all = np.concatenate([train_fit[0], train_fit[0][:, attr_mirror]])
    skel_mean, skel_basis, skel_ratio = pca(ell_all, config.skeleton_components)

    wide_lo, wide_hi = lo, hi
    lo, hi, bound_lo, bound_hi = ranges.fold_free_ranges(rig, template.reshape(-1, 3), faces, skin_idx, skin_w, lo, hi)
    capped = [table[a][0] for a in np.flatnonzero((lo > wide_lo) | (hi < wide_hi))]
    log(f"  ranges capped where an attribute alone would fold (base and ultra): {len(capped)} of {len(lo)}")
    combined_caps = []
    if config.combined_fold_caps:
        meshes = ranges.level_meshes(template.reshape(-1, 3), faces, skin_idx, skin_w, rig.joint_count)
        lo, hi, combined_caps = ranges.combined_fold_free_ranges(
            decouple.transform_derivatives(rig), rig.attr_is_scale, [row[0] for row in table], meshes, lo, hi)
        log(f"  ranges capped where attributes edited together would fold (families, pairs): {len(combined_caps)} caps")

    log("stage 5/5: expressions and keypoints")
    expr_idx, expr_basis = expression_basis(root, model_to_full)
    template = template.reshape(-1, 3)
    joints_rest = rest_world(rig)[:, :3, 3]
    # The rules pick vertices by argmax; on the float32 values the files store, so that float64 noise
    # of the summations (thread-dependent) cannot flip a near tie between two runs.
    as_stored = lambda a: np.asarray(a, dtype=np.float32).astype(np.float64)
    geometry = kp.Geometry(as_stored(template), mh.BODY_VERTEX_COUNT,
                           {"L": (eye_start, eye_count), "R": (eye_start + eye_count, eye_count)},
                           as_stored(normalised), names, parents, as_stored(joints_rest),
                           expr_idx, as_stored(expr_basis), EXPRESSION_NAMES)
    log(f"  done in {time.time() - start:.0f} s")
    return dict(
        config=config, names=names, parents=parents, table=table, rig=rig, base=base,
        faces=faces, face_uvs=face_uvs, uvs=base.uvs, eye_count=eye_count,
        template=template, surface_basis=surface_basis.reshape(len(surface_basis), -1, 3), surface_ratio=surface_ratio,
        skel_mean=skel_mean, skel_basis=skel_basis, skel_ratio=skel_ratio,
        skin_idx=skin_idx, skin_w=skin_w, skin_lost=lost, skin_dense=skin_source,
        attribute_ranges=(lo, hi), uncapped_ranges=(wide_lo, wide_hi), fold_bounds=(bound_lo, bound_hi),
        combined_fold_caps=combined_caps,
        expr_idx=expr_idx, expr_basis=expr_basis, keypoints=kp.keypoint_sets(geometry),
        train_fit=train_fit, test_fit=test_fit, posed=posed, heads=heads, phen=phen,
        rest_train=rest_train, rest_test=rest_test, vertex_mirror=vertex_mirror, attr_mirror=attr_mirror,
        seconds=time.time() - start,
    )
