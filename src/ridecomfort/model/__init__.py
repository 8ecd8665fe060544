"""ridecomfort.model."""
