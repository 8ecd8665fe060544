"""ridecomfort.excitation."""
