"""CMAC Q-learning agents for stride frequency and frontal balance."""
