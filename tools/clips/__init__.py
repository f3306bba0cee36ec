"""Retargeted CMU clips for the viewer's motion playback, shipped as int16 Euler angles (docs/pose.md)."""
