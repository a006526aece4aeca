"""One in-process run: the world and the gait stepped together, what it records, its checks."""
