"""Physical constants every case shares: gravity and the reference density of water (SI)."""

G = 9.81  # [m/s^2]
RHO0 = 1000.0  # [kg/m^3]
