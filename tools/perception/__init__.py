"""MediaPipe's perception models (TFLite, Apache-2.0 npm packages) converted to ONNX for the photo fitter.

`python -m tools.perception.convert` is the one command; docs/perception.md describes the models,
the checks against TFLite and what does not convert.
"""
