"""ridecomfort.evaluate."""
