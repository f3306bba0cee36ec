"""A plain numpy reference of the viewer's body measurements (src/measure/, docs/measurements.md)."""
