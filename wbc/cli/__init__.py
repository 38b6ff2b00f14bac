"""The ``wbc`` command line."""
