"""Live exploration of a design: a local web app (Dash) on the spectral solver."""
