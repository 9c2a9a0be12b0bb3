"""Offline analysis of recorded runs: arrays, gait events, plots, reports, video."""
