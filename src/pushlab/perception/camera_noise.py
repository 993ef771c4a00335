"""The overhead camera's measured noise against the tag's side, for the `mocap` sensor's model.

Written by `python benchmarks/camera_error.py --noise-model FILE` from the stored run in
benchmarks/control-runs/camera_error.jsonl (30 frames a shape at random poses); do not edit.
Each row: a shape, its tag's side (m), the sd of one frame's x, y (m) and theta (rad)."""

MEASURED = (
    ("tri1", 0.03489, 1.718e-04, 2.410e-04, 2.106e-02),
    ("tri2", 0.03866, 2.358e-04, 2.438e-04, 2.234e-02),
    ("tri3", 0.04175, 3.069e-04, 3.155e-04, 2.221e-02),
    ("butter", 0.04493, 1.912e-04, 1.752e-04, 2.007e-02),
    ("ellip1", 0.06714, 1.853e-04, 1.780e-04, 4.689e-03),
    ("hex", 0.06939, 1.973e-04, 1.997e-04, 3.832e-03),
    ("ellip2", 0.07462, 2.203e-04, 2.076e-04, 4.135e-03),
    ("ellip3", 0.07964, 2.442e-04, 2.279e-04, 4.276e-03),
    ("rect2", 0.07991, 2.462e-04, 2.253e-04, 4.140e-03),
    ("rect3", 0.07994, 2.465e-04, 2.234e-04, 4.089e-03),
    ("box:0.10x0.15", 0.08000, 2.479e-04, 2.238e-04, 4.035e-03),
    ("square:0.09", 0.08000, 2.484e-04, 2.252e-04, 4.046e-03),
    ("rect1", 0.08000, 2.484e-04, 2.252e-04, 4.046e-03),
)
