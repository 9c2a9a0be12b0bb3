"""``tfs`` sub-commands provided by tfs_pattern_gen."""
