# Google Benchmark programs (issue 6).
