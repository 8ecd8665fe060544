"""ridecomfort.report."""
