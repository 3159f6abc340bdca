"""Many runs: the report's reproduction (`mobicoop paper`), sweeps, benchmarks and the
sampled-data stability analysis.
"""
