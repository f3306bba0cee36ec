"""The shipped motion clips (``python -m tools.clips``): the codec round-trips within half a code, the
committed files match the manifest, and each clip decodes inside the joint limits; the presets
generator's turns give the rotations they state."""
import hashlib
import json

import numpy as np

from tools.tests.conftest import MODEL_DIR, REPO
from tools.clips import codec

CLIPS = REPO / "public" / "clips"


def test_codec_round_trips_within_half_a_code():
    rng = np.random.default_rng(3)
    theta = rng.uniform(-np.pi, np.pi, (20, 5, 3))
    theta[:, 2] = 0  # a joint that never moves is not shipped
    translation = rng.uniform(-3, 3, (20, 3))
    data, channels = codec.encode(theta, translation)
    assert len(channels) == 12 and 2 not in channels[:, 0]
    assert len(data) == 20 * (12 + 3) * 2
    back, moved = codec.decode(data, 20, channels, 5)
    assert np.abs(back - theta).max() <= codec.ANGLE_STEP / 2 + 1e-15
    assert np.abs(moved - translation).max() <= codec.TRANSLATION_STEP / 2 + 1e-15
    try:
        codec.decode(data[:-2], 20, channels, 5)
    except ValueError as e:
        assert "codes" in str(e)
    else:
        raise AssertionError("a short clip file was accepted")


def test_shipped_clips_match_the_manifest_and_lie_inside_the_limits(model):
    from tools.clips.__main__ import skeleton_digest

    manifest = json.loads((CLIPS / "manifest.json").read_text())
    assert manifest["joints"] == model.joint_names
    assert manifest["skeletonSha256"] == skeleton_digest(model), (
        "the clips were retargeted to another skeleton or other joint limits: run "
        "`tools/.venv/bin/python -m tools.clips` and `python -m tools.clips.presets` after a model rebuild")
    lower, upper = model.t["jointLimits.lower"], model.t["jointLimits.upper"]
    assert 4 <= len(manifest["clips"]) <= 8
    for clip in manifest["clips"]:
        data = (CLIPS / clip["file"]).read_bytes()
        assert len(data) == clip["bytes"] and hashlib.sha256(data).hexdigest() == clip["sha256"]
        theta, _ = codec.decode(data, clip["frames"], clip["channels"], len(model.joint_names))
        # Rounding to the nearest code moves a clamped angle by at most half a code past its limit.
        assert np.all(theta >= lower - codec.ANGLE_STEP / 2 - 1e-7)
        assert np.all(theta <= upper + codec.ANGLE_STEP / 2 + 1e-7)
        assert clip["maxAngleErrorDegrees"] <= np.degrees(codec.ANGLE_STEP / 2) + 1e-12
    assert (CLIPS / "SOURCE.md").exists()
    assert MODEL_DIR.exists()


def test_preset_turns_move_bones_as_stated(model):
    from scipy.spatial.transform import Rotation

    from tools.atlas_learn import dqs
    from tools.atlas_ref import forward as fw
    from tools.clips import presets

    names = model.joint_names
    world = dqs.rest_world(model)
    presets._CONTEXT.update(world=world, names=names, parents=model.parents, model=model,
                            lower=model.t["jointLimits.lower"], upper=model.t["jointLimits.upper"])
    mirror = np.array([j["mirror"] for j in model.meta["joints"]])
    spec = {"upperarm01": presets.sides([("z", 52)], [("x", -30)])}
    theta = presets.pose(spec, world[:, :3, :3], names, model.parents, mirror)
    p = fw.identity_params(model)
    p["rotations"] = theta
    posed, _ = fw.joint_transforms(model, np.zeros(0), np.zeros(len(model.meta["skeletalAttributes"])), theta,
                                   np.zeros(3))
    left, right = names.index("upperarm01.L"), names.index("upperarm01.R")
    turn = Rotation.from_rotvec(np.radians(52) * np.array([0, 0, 1.0])).as_matrix()
    # The left arm turns 52° about the body's forward axis; the right arm, stated as the left's
    # 30° forward swing about x and mirrored, swings forward too (the mirror of a turn about x is itself).
    assert np.abs(posed[left, :3, 1] - turn @ world[left, :3, 1]).max() < 1e-9
    swing = Rotation.from_rotvec(np.radians(-30) * np.array([1.0, 0, 0])).as_matrix()
    assert np.abs(posed[right, :3, 1] - swing @ world[right, :3, 1]).max() < 1e-9
