"""The project layer: a project folder in, files out."""
