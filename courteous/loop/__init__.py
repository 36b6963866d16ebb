"""The loop's array side: the per-step spatial index of every car (`cells`) and, next,
every car's state in arrays (the fleet) and the kernels that step them.

Nothing here imports the sensors, the simulators or the loop object (`courteous.cosim`):
the sensors and the safety monitor import from here.
"""
