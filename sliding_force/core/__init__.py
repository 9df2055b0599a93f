"""The maths of sliding_force: plant, sensor, environment, law, estimator, references and
metrics in plain Python. Nothing here imports rclpy."""
