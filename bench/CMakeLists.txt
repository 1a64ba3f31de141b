# Google Benchmark programs. Figures go to docs/performance.md; never timed in tests.
