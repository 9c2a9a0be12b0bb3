"""MuJoCo simulation bridge, run recorder, bag tools, launcher and the tfs CLI."""
