"""The robot as every layer knows it: its description, configuration, sensors and readouts."""
