"""The truth the loop acts on: the MuJoCo world (`World`: scene, materials, sim, pushers, the Panda in
`arm/`, video) and `ModelWorld`, whose truth is a push model. The world simulates the sensors' hardware
(the laser's rays, through `pushlab.perception.scanner`); what the robot makes of them is perception's.

Names load on first use, so `ModelWorld` does not import MuJoCo."""

from importlib import import_module

_WHERE = {"World": "world", "video_available": "world", "MATERIALS": "materials", "get_material": "materials",
          "ModelWorld": "model_world"}
__all__ = sorted(_WHERE)


def __getattr__(name: str):
    if name not in _WHERE:
        raise AttributeError(f"module 'pushlab.world' has no attribute {name!r}")
    return getattr(import_module(f"pushlab.world.{_WHERE[name]}"), name)
