"""The learned parts of the default model (issue 5; paper §3.3, §3.4, supplement §E): joint limits,
CMU mocap retargeted to the model's skeleton, sparse non-linear pose correctives trained on
dual-quaternion-skinning targets, a VAE pose prior and a hand pose space. ``python -m tools.atlas_learn``
runs it after the base build (tools/README.md)."""
