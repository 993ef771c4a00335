"""What the robot sees: the tilting laser scanner (`scanner`, MuJoCo ray casts), the top-face tracker that
fits the object's pose to its points (`tracker`), and the measured error model of what they report
(`error_model`). Nothing here knows the true pose: the scanner sees the simulated scene, the tracker only
points."""
