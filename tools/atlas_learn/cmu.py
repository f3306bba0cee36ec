"""Readers for the CMU mocap ASF (skeleton) and AMC (motion) files and their forward kinematics.

The convention is the one the CMU files are written in (and that the common ``amc_parser`` uses):
a bone's rest frame is ``C = Rz(az) Ry(ay) Rx(ax)`` of its ``axis`` angles, a frame's rotation of the
bone is ``M = Rz(rz) Ry(ry) Rx(rx)`` of its dof values (missing dofs are 0), and the bone's world
rotation is ``W_b = W_parent · C · M · C⁻¹`` (root: ``C · M · C⁻¹``). At the rest pose every ``W`` is
the identity, so ``W_b`` is the world rotation that carries bone b from its rest direction
(``direction``, world coordinates) to the frame's direction.
"""
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class Bone:
    """One ASF bone: ``direction`` [3] (world, rest), ``axis`` [3] degrees, ``dofs`` like ("rx", "rz")."""

    name: str
    direction: np.ndarray
    axis: np.ndarray
    dofs: tuple


@dataclass(frozen=True)
class Skeleton:
    """An ASF skeleton: bones by name (the root included, with dofs rx ry rz) and each bone's parent."""

    bones: dict
    parent: dict

    def order(self):
        """Bone names with parents before children."""
        out, todo = ["root"], ["root"]
        children = {}
        for child, p in self.parent.items():
            children.setdefault(p, []).append(child)
        while todo:
            for c in children.get(todo.pop(0), []):
                out.append(c)
                todo.append(c)
        return out


def _rot(axis, angle):
    c, s = np.cos(angle), np.sin(angle)
    r = np.zeros(np.shape(angle) + (3, 3))
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    r[..., axis, axis] = 1.0
    r[..., i, i], r[..., j, j] = c, c
    r[..., i, j], r[..., j, i] = -s, s
    return r


def zyx_matrix(angles_deg):
    """[...,3] degrees (x, y, z) -> [...,3,3] ``Rz Ry Rx`` (the ASF/AMC composition)."""
    a = np.deg2rad(np.asarray(angles_deg, dtype=np.float64))
    return _rot(2, a[..., 2]) @ _rot(1, a[..., 1]) @ _rot(0, a[..., 0])


def read_asf(path):
    """Parse an ASF file into a :class:`Skeleton`."""
    lines = [ln.strip() for ln in Path(path).read_text().splitlines()]
    bones = {"root": Bone("root", np.zeros(3), np.zeros(3), ("rx", "ry", "rz"))}
    parent = {}
    section, cur = None, None
    for ln in lines:
        if ln.startswith(":"):
            section = ln.split()[0]
            continue
        words = ln.split()
        if not words:
            continue
        if section == ":bonedata":
            if words[0] == "begin":
                cur = {"dofs": ()}
            elif words[0] == "end":
                bones[cur["name"]] = Bone(cur["name"], cur["direction"], cur["axis"], cur["dofs"])
            elif words[0] == "name":
                cur["name"] = words[1]
            elif words[0] == "direction":
                cur["direction"] = np.array([float(w) for w in words[1:4]])
            elif words[0] == "axis":
                cur["axis"] = np.array([float(w) for w in words[1:4]])
            elif words[0] == "dof":
                cur["dofs"] = tuple(words[1:])
        elif section == ":hierarchy" and words[0] not in ("begin", "end"):
            for child in words[1:]:
                parent[child] = words[0]
    return Skeleton(bones, parent)


def read_amc(path, skeleton, stride=1):
    """Every ``stride``-th frame of an AMC file: {bone: [F,3] degrees (x, y, z), 0 where no dof},
    plus ``"root.translation"`` [F,3] in ASF length units."""
    names = list(skeleton.bones)
    frames = []
    current = None
    for ln in Path(path).read_text().splitlines():
        if not ln or ln[0] in "#:":
            continue
        words = ln.split()
        if words[0].isdigit() and len(words) == 1:
            current = {}
            frames.append(current)
        else:
            current[words[0]] = [float(w) for w in words[1:]]
    frames = frames[::stride]
    out = {n: np.zeros((len(frames), 3)) for n in names}
    out["root.translation"] = np.zeros((len(frames), 3))
    axis_of = {"rx": 0, "ry": 1, "rz": 2}
    for f, values in enumerate(frames):
        for name, v in values.items():
            if name == "root":
                out["root.translation"][f] = v[:3]
                out["root"][f] = v[3:6]
                continue
            for dof, value in zip(skeleton.bones[name].dofs, v):
                out[name][f, axis_of[dof]] = value
    return out


def world_rotations(skeleton, motion):
    """{bone: [F,3,3]} world rotations W_b of every frame (identity at the rest pose)."""
    world = {}
    for name in skeleton.order():
        bone = skeleton.bones[name]
        c = zyx_matrix(bone.axis)
        local = c @ zyx_matrix(motion[name]) @ c.T
        world[name] = local if name == "root" else world[skeleton.parent[name]] @ local
    return world
