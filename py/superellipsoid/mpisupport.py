"""The plugin's scenes under YADE's MPI domain decomposition, ``yade.mpy``.

Every rank runs the same script (``mpiexec -np N yade -n -x script.py``): it builds the whole scene, sets
``O.engines = engines(...)``, gives each particle its ``subdomain`` (1 to N - 1; walls and facets stay on the
master, 0), calls :func:`prepareForMpy` and then ``mp.mpirun(steps)``::

	from yade import mpy as mp
	from superellipsoid import engines, prepareForMpy
	...
	O.engines = engines(gravity=(0, 0, -9.81))
	for b in particles:
		b.subdomain = 1 if b.state.pos[0] < 0 else 2
	prepareForMpy()
	mp.mpirun(1000, withMerge=True)

What it does, and why: mpy drives the engine labelled ``collider`` (``engines()`` labels the
:yref:`SuperellipsoidCollider` so) and looks engines up by their exact class name, which misses the
SuperellipsoidCollider, a subclass of the InsertionSortCollider it asks for: its lookup is made to accept subclasses.
A negative (relative) verlet distance is made absolute from the whole scene, the same on every rank; left to each
rank, the master, which keeps no particle, would set it to 0 and collide every step. The collider finds the shared
edges of coplanar facets again whenever facets are erased or re-inserted, as mpy does when it splits the scene.
"""
from yade import O
from yade.wrapper import Sphere, Superellipsoid, SuperellipsoidCollider


def prepareForMpy():
	"""Make the current scene ready for ``yade.mpy`` (module docstring); call it on every rank after building the scene
	and its engines, before ``mp.mpirun``. Returns the collider's verlet distance [m]. ValueError if the engines have
	no SuperellipsoidCollider or the scene no particle."""
	colliders = [e for e in O.engines if isinstance(e, SuperellipsoidCollider)]
	if len(colliders) != 1:
		raise ValueError("prepareForMpy: O.engines must hold one SuperellipsoidCollider (superellipsoid.engines() makes it), found %d" % len(colliders))
	collider = colliders[0]
	if collider.label != 'collider':
		collider.label = 'collider'
		O.engines = O.engines  # publishes the label (mpy uses the name `collider`)
	if collider.superellipsoidVerletDist != 0 and any(b is not None and isinstance(b.shape, Superellipsoid) for b in O.bodies):
		collider.verletDist, collider.superellipsoidVerletDist = collider.superellipsoidVerletDist, 0
	if collider.verletDist < 0:
		collider.verletDist = -collider.verletDist * _smallestParticleSize()
	_findSubclassesInMpy()
	return collider.verletDist


def _smallestParticleSize():
	"""The smallest sphere radius or super-ellipsoid half-length of the scene [m] (the collider's rule for a relative
	verlet distance)."""
	sizes = [
	        b.shape.smallestHalfLength() if isinstance(b.shape, Superellipsoid) else b.shape.radius
	        for b in O.bodies
	        if b is not None and isinstance(b.shape, (Sphere, Superellipsoid))
	]
	if not sizes:
		raise ValueError("prepareForMpy: the scene has no sphere or super-ellipsoid (build it before calling prepareForMpy)")
	return min(sizes)


def _findSubclassesInMpy():
	"""yade.mpy's typedEngine(name) with subclasses of the named class accepted (once)."""
	import yade.mpy as mp
	if getattr(mp.typedEngine, 'acceptsSubclasses', False):
		return

	def typedEngine(name):
		return [e for e in O.engines if name in (c.__name__ for c in type(e).__mro__)][0]

	typedEngine.acceptsSubclasses = True
	typedEngine.__doc__ = "The first engine of class `name` or of a subclass of it (superellipsoid.prepareForMpy)."
	mp.typedEngine = typedEngine
