"""The simulation: the skater's pybullet world, its odometry, randomised worlds and the GUI."""
