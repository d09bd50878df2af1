"""Models and pictures in and out: model files (TOML/JSON), bounded document reading, atomic writes,
a content-addressed model archive, and pictures of models and BDDs.
"""
