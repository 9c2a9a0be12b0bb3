"""Reaction-torque walking controller, standing controller and high-level supervisor."""
