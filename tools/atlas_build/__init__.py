"""Offline pipeline that builds the embedded ATLAS-format default body model from CC0 MakeHuman data.

Run ``tools/build_model.sh`` (see tools/README.md); the stages live in one module each.
"""
