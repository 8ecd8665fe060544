"""ridecomfort.library."""
