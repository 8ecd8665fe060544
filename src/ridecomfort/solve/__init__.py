"""ridecomfort.solve."""
