"""Low-level building blocks shared across the package, importing nothing else of it:
`cells`, the uniform-grid cell list (compiled with numba) that the sensors' visibility and
the safety monitor's broad phase use."""
