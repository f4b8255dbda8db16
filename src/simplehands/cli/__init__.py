"""The ``simplehands`` command line: thin commands over library calls."""
