"""The 1975 executive's frame: the one definition of the frame time (independent of the machine
model)."""

FRAME_S = 0.05
"""s: one frame of the cyclic executive (20 Hz); every integrator step of MAINMN1/2 is 0.05 s."""
FRAME_HZ = 20
"""frames per second."""
