"""What the skater is asked to do: /cmd_vel's commands, timed targets, the course, the track."""
