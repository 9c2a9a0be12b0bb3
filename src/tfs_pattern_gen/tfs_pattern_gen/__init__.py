"""Truncated Fourier Series joint patterns and the GAOFSF genetic algorithm."""
