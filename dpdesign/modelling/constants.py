"""Physical constants of the models."""

#: gravitational acceleration, m/s^2 (JONSWAP spectrum, IMU gravity contamination 3.2.2)
GRAVITY = 9.81
