"""The project's command line, ``tfs``."""
