"""Benchmarks and the scripts that write docs/results/ (development tooling, not tsreg)."""
