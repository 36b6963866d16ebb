"""The road network: one model of any road layout (`model`), read from a SUMO net (`read`)."""
