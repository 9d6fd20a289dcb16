# Benchmark programs. Each prints its figures; docs/BENCHMARKS.md records them
# with the command that produced them.
