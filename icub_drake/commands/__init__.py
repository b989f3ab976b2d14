"""Subcommands of the `icub-drake` CLI, one module each."""
