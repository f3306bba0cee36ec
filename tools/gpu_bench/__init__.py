"""The viewer's WGSL evaluation (shaders/*.wgsl) run and timed with wgpu-native outside a browser;
see docs/benchmarks.md ("Without a browser")."""
