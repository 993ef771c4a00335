"""The Franka Panda arm as a pusher: model and mount, IK, collision checks, motion planning, the straight
push, the arm-safety candidate filter, and `PandaPusher` (panda.py)."""
