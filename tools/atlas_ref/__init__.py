"""Plain numpy reference of the ATLAS-format forward model (paper §3.1, supplement §C).

Other implementations (Rust/wasm, TypeScript, WGSL) are tested against this one on the
fixtures written by ``tools/make_fixtures.py``. It favours readability over speed.
"""
