"""ridecomfort.study."""
