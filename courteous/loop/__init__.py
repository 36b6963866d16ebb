"""The loop's fleet kernels: every car of a step at once (`courteous.loop.fleet`)."""
