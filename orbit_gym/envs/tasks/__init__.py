"""The tasks: each one module holding its observation, reward and termination kernels (`band`, `slot`)."""
