"""Shared machinery of the scenario scripts (scripts/packing.py, drum.py, hopper.py) of You & Zhao (2018).

Every scene is written once and runs with either particle model:

* ``se``: one :yref:`Superellipsoid` per particle (shape indices s1 = s2 = ``shapeIndex``);
* ``ms``: a multi-sphere clump of ``spheres`` members approximating the ellipsoid (:mod:`superellipsoid.multisphere`).

The machinery has one module per concept; this module gathers their public names for the scripts (``scenario.X``):

* :mod:`.options` -- :func:`parseOptions` (the common command-line options, or the row of a yade-batch table,
  validated by the C++ classes' own rules where they own them), :func:`halfLengthsFor` and the argparse types
  (:func:`dampingValue` among them);
* :mod:`.particles` -- :func:`particleVolume`, :func:`createMaterial`, :func:`addParticle`, :func:`randomOrientation`,
  :func:`randomPlacement`, :func:`randomPlacementInColumn`, :func:`seedGenerators`;
* :mod:`.measures` -- :func:`particleFrame`, :func:`particleAxis`, :func:`insideParticle`, :func:`supportValues`,
  :func:`supportExtent`, :func:`centresAndMasses`, :func:`kineticEnergy`, :func:`unbalancedForce`,
  :func:`contactPairs`, :func:`coordinationNumber`, :func:`orderParameters`;
* :mod:`.output` -- :class:`ResultWriter` (result.json, CSV time series, PNG plots, VTK snapshots, progress lines),
  :class:`Undefined`, :func:`formatMeasured`.

Particle shape conventions (``--aspect`` AR = long / short half-length): prolate (AR > 1) has one long local x axis,
(a, b, c) = (AR c, c, c); oblate (AR < 1) has two long axes x, y and a short z axis, (a, a, AR a); AR = 1 is a
sphere. The size is the diameter of the sphere of the same volume (the exact super-ellipsoid volume for se with
shapeIndex > 2; the ellipsoid's volume for ms, whose clump carries the ellipsoid's mass and inertia). The particle's
*axis* is its symmetry axis: the long axis of a prolate, the short axis (disc normal) of an oblate particle.
"""

from .options import COMMON_OPTIONS, dampingValue, halfLengthsFor, nonNegativeFloat, nonNegativeInt, optionName, parseOptions, positiveFloat, positiveInt  # noqa: F401
from .particles import addParticle, createMaterial, particleVolume, randomOrientation, randomPlacement, randomPlacementInColumn, seedGenerators  # noqa: F401
from .measures import centresAndMasses, contactPairs, coordinationNumber, energyBalance, insideParticle, kineticEnergy, orderParameters, particleAxis, particleFrame, startEnergyTracking, supportExtent, supportValues, unbalancedForce  # noqa: F401
from .output import NOT_FINITE, ResultWriter, Undefined, formatMeasured  # noqa: F401
