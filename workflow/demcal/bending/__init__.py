"""The compressed-mat bending test on the venv side: curve comparison, summaries, figures."""
