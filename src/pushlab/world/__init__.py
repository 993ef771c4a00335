"""The MuJoCo world: scene builder, materials, pushers, laser scanner, tracker, `World`."""
