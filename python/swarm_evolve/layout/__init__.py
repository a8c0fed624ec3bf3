"""Parameter layouts: one member vector cut into named blocks of network weights and tunable gains."""

from swarm_evolve.layout.blocks import Gain, GainBlock, GainTarget, WeightBlock
from swarm_evolve.layout.build import mission_layout, policy_layout, training_layout
from swarm_evolve.layout.gains import with_gains
from swarm_evolve.layout.layout import Layout, LayoutError

__all__ = ["Gain", "GainBlock", "GainTarget", "Layout", "LayoutError", "WeightBlock", "mission_layout",
           "policy_layout", "training_layout", "with_gains"]
