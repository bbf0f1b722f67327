"""Full-order planar biped with point feet and ATRIAS-like parallelogram legs (Secer & Cinar)."""

from runlab.biped.model import PlanarBiped, standing_configuration
from runlab.biped.params import BipedParams, cylinder_link_inertia

__all__ = ["BipedParams", "PlanarBiped", "cylinder_link_inertia", "standing_configuration"]
