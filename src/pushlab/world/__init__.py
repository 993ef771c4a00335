"""The MuJoCo world: scene builder, materials, pushers, laser scanner, tracker, `World`."""

from pushlab.world.materials import MATERIALS, get_material
from pushlab.world.world import World, video_available

__all__ = ["MATERIALS", "World", "get_material", "video_available"]
