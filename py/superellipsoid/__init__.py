"""Super-ellipsoid and multi-sphere particles for YADE (You & Zhao 2018, Powder Technology).

Inside yade::

	from superellipsoid import superellipsoid, engines, criticalTimeStep
	O.engines = engines(gravity=(0, 0, -9.81), restitution=0.5)
	O.bodies.append(superellipsoid((0, 0, 0.05), (0.02, 0.01, 0.01), shapeIndices=(2, 2)))
	O.dt = criticalTimeStep()

The same ellipsoid as a clump of 9 spheres with the exact ellipsoid mass and inertia: ``multisphere((0.1, 0, 0.05),
(0.02, 0.01, 0.01), 9)``. Scenario helpers (options, results, VTK) are in ``superellipsoid.scenario``.
"""
from .bodies import setAngularVelocity, superellipsoid, superellipsoidShape
from .engines import criticalTimeStep, engines, hertzContactTime, linearContactTime
from .multisphere import multisphere, multisphereMembers, multisphereShapeError

__all__ = ['superellipsoid', 'superellipsoidShape', 'setAngularVelocity', 'engines', 'criticalTimeStep', 'hertzContactTime', 'linearContactTime', 'multisphere', 'multisphereMembers', 'multisphereShapeError']
