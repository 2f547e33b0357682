"""Benchmarks behind `rcc bench ...`: each module has add_arguments(parser) and run(args) -> int."""
