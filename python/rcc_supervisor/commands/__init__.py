"""Subcommands of `rcc`: each module has main(args) -> exit code."""
