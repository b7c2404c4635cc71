"""Measures of a scene of particles, the same for both models: particle frames and support, inside tests, energies
(kinetic, and the balance of YADE's energy tracker), contacts, coordination and orientational order, and the
equivalents of YADE's scene utilities that are right on super-ellipsoids and clumps (:func:`aabbExtrema`,
:func:`porosity`, :func:`voxelPorosity`, :func:`fabricTensor`, :func:`stress`, :func:`kineticEnergy`).

YADE's ``utils`` functions of the same purpose know spheres only (YADE 2023.02a, measured by
tests/checks/checkYadeUtilities.py): ``utils.aabbExtrema`` is NaN without spheres and leaves the super-ellipsoids out
of mixed scenes, ``utils.porosity`` counts spheres only (1.0 for super-ellipsoids; clump members as often as they
overlap), ``utils.voxelPorosity`` reads a super-ellipsoid as a sphere, ``utils.fabricTensor()`` and
``utils.getStress()`` take their default region or volume from ``aabbExtrema`` (NaN without spheres; mixed scenes:
the spheres' box). Right on these scenes: ``utils.kineticEnergy``, ``utils.fabricTensor(extrema=[lower, upper])``,
``utils.getStress(volume)`` for contacts between particles (a clump's centre taken for its members', periodic images
included; a contact with a wall or facet gets the boundary body's position as its centre, :func:`stress` the contact
point), and ``utils.voxelPorosity`` and ``utils.aabbExtrema`` on spheres and clumps only.

*Particles* are super-ellipsoids, spheres that are no clump member, and clumps (:func:`particleIds`); walls, facets
and boxes are *boundaries*. A clump's contacts (its members') act on the clump as a whole.
"""
import math
import numbers

import numpy as np

from yade import O, utils
from yade.minieigenHP import Vector3
from yade.wrapper import PolySuperellipsoid, Sphere, Superellipsoid


def particleFrame(body):
	"""(R, h, (s1, s2)) of a particle body: the 3x3 local-to-global rotation, the half-lengths [m] along its local axes
	and its shape indices (F = (|x/a|^s2 + |y/b|^s2)^(s1/s2) + |z/c|^s1 - 1, as :yref:`Superellipsoid`).

	For a super-ellipsoid they are its shape's; for an ms clump they are the ellipsoid it represents, recovered from
	the clump's exact ellipsoid mass and principal inertia: h_k^2 = 5 (I_i + I_j - I_k) / (2 m). For a
	poly-super-ellipsoid: its shape's frame and the mean of each axis's two half-lengths (:func:`polyFrame` has the
	exact shape).
	"""
	rotation = np.array(body.state.ori.toRotationMatrix())
	if isinstance(body.shape, PolySuperellipsoid):
		frame = polyFrame(body)
		return frame['rotation'], 0.5 * (frame['positive'] + frame['negative']), frame['indices']
	if isinstance(body.shape, Superellipsoid):
		return rotation, np.array(body.shape.halfLengths), tuple(float(x) for x in body.shape.shapeIndices)
	inertia = np.array(body.state.inertia)
	return rotation, np.sqrt(5.0 * (inertia.sum() - 2.0 * inertia) / (2.0 * body.state.mass)), (2.0, 2.0)


def polyFrame(body):
	"""A poly-super-ellipsoid body's shape, as a dict: ``rotation`` (3x3, the shape's frame to global), ``positive`` and
	``negative`` (the half-lengths along its +x, +y, +z and -x, -y, -z [m]), ``origin`` (where the pieces meet, in that
	frame, from the centre [m]) and ``indices`` (s1, s2)."""
	shape = body.shape
	frame = shape.shapeFrame()
	return dict(
	        rotation=np.array((body.state.ori * frame).toRotationMatrix()),
	        positive=np.array(shape.halfLengths),
	        negative=np.array(shape.negativeHalfLengths),
	        origin=np.array(frame.conjugate() * shape.octantOrigin()),
	        indices=tuple(float(x) for x in shape.shapeIndices)
	)


def particleAxis(body):
	"""Unit vector (global) of the particle's symmetry axis: the local axis of the most distinct half-length
	(the long one of a prolate, the short one of an oblate particle); an arbitrary local axis for a sphere."""
	rotation, half, _ = particleFrame(body)
	distinct = [abs(2 * half[k] - half[(k + 1) % 3] - half[(k + 2) % 3]) for k in range(3)]
	return rotation[:, int(np.argmax(distinct))]


def supportValues(rotations, half, shapeIndices, directions):
	"""Extents [m] of particles from their centres along unit global directions (support function).

	:param rotations: (M, 3, 3) local-to-global rotation matrices; :param half: half-lengths (3,) or (M, 3) [m];
	:param shapeIndices: (s1, s2) of :yref:`Superellipsoid`; :param directions: (M, 3) unit vectors.
	:return: (M,) array, the exact support value: the surface is the unit sphere of the nested norm
	   ||(||(x/a, y/b)||_s2, z/c)||_s1, whose dual gives ||(||(a n_x, b n_y)||_q2, c n_z)||_q1 with n in the local frame
	   and 1/s + 1/q = 1. An ms clump lies inside its ellipsoid (2, 2), so it extends no farther.
	"""
	local = np.abs(np.einsum('mji,mj->mi', np.asarray(rotations, dtype=float), np.asarray(directions, dtype=float))) * half
	q1, q2 = (s / (s - 1.0) for s in shapeIndices)
	if q1 == q2:  # the same norm unnested: the placements (and so the published runs) of s1 = s2 stay bit for bit
		return (local**q1).sum(axis=1)**(1.0 / q1)
	inPlane = (local[:, 0]**q2 + local[:, 1]**q2)**(1.0 / q2)
	return (inPlane**q1 + local[:, 2]**q1)**(1.0 / q1)


def supportExtent(body, direction):
	"""Extent [m] of the particle body from its centre along a unit global direction (see :func:`supportValues`; a
	poly-super-ellipsoid's from its shape's support point)."""
	if isinstance(body.shape, PolySuperellipsoid):
		return _polyReach(body, np.asarray(direction, dtype=float)[None])[0]
	rotation, half, indices = particleFrame(body)
	return float(supportValues(rotation[None], half, indices, np.asarray(direction, dtype=float)[None])[0])


def shapeReach(shape, orientation, directions):
	"""Extents [m] from its centre of a super-ellipsoid shape (a poly-super-ellipsoid's too) placed at the Quaternion
	`orientation` (body to global), along the unit global `directions` (M, 3), from the shape's support point."""
	local = [orientation.conjugate() * Vector3(*d) for d in directions]
	return np.array([d.dot(shape.supportPoint(d)) for d in local])


def _polyReach(body, directions):
	"""Extents [m] of a poly-super-ellipsoid body from its centre along the unit global `directions` (M, 3)."""
	return shapeReach(body.shape, body.state.ori, directions)


def insideParticle(body, points, solid=False):
	"""Boolean mask of the (M, 3) global points [m] inside the particle.

	:param bool solid: for an ms clump, test the member spheres instead of the ellipsoid it represents.
	"""
	points = np.asarray(points, dtype=float)
	if solid and body.isClump:
		inside = np.zeros(len(points), dtype=bool)
		for memberId in body.shape.members:
			member = O.bodies[memberId]
			inside |= ((points - np.array(member.state.pos))**2).sum(axis=1) < member.shape.radius**2
		return inside
	if isinstance(body.shape, PolySuperellipsoid):
		frame = polyFrame(body)
		y = (points - np.array(body.state.pos)) @ frame['rotation'] - frame['origin']
		u, (s1, s2) = np.abs(y) / np.where(y >= 0, frame['positive'], frame['negative']), frame['indices']
	else:
		rotation, half, (s1, s2) = particleFrame(body)
		u = np.abs((points - np.array(body.state.pos)) @ rotation / half)
	return (u[:, 0]**s2 + u[:, 1]**s2)**(s1 / s2) + u[:, 2]**s1 < 1.0


def centresAndMasses(ids):
	"""(centres (M, 3) [m], masses (M,) [kg]) of the particles `ids`."""
	return np.array([list(O.bodies[i].state.pos) for i in ids]).reshape(-1, 3), np.array([O.bodies[i].state.mass for i in ids])


def kineticEnergy(ids=None):
	"""Total kinetic energy [J] of the particles `ids` (bodies or clumps): translational plus rotational about the
	principal axes, 1/2 m v^2 + 1/2 sum L_k^2 / I_k with the angular momentum L in the body frame for aspherical bodies
	(which NewtonIntegrator integrates), 1/2 sum I_k w_k^2 for the others.

	:param ids: body ids; None: every dynamic body that is no clump member, the bodies whose energy
	   ``utils.kineticEnergy`` sums (it gives the same value, tests/checks/checkYadeUtilities.py).
	"""
	if ids is None:
		ids = [body.id for body in O.bodies if body is not None and body.dynamic and not body.isClumpMember]
	total = 0.0
	for i in ids:
		body = O.bodies[i]
		state = body.state
		if body.aspherical:
			rotational = 0.5 * float(np.sum(np.array(state.ori.conjugate() * state.angMom)**2 / np.array(state.inertia)))
		else:
			rotational = 0.5 * float(np.dot(np.array(state.inertia), np.array(state.ori.conjugate() * state.angVel)**2))
		total += 0.5 * state.mass * state.vel.squaredNorm() + rotational
	return total


def startEnergyTracking():
	"""Turn YADE's energy tracker on (O.trackEnergy) with its sums cleared and run one step, after which the terms that
	are states (kinetic, elastPotential) hold values; return O.energy.total() then [J], the reference of
	:func:`energyBalance`."""
	O.energy.clear()
	O.trackEnergy = True
	O.step()
	return O.energy.total()


def energyBalance(reference):
	"""YADE's energy tracker summed up (``superellipsoid.engines()`` feeds it from every contact and the integrator):
	``terms`` (O.energy's entries [J]: kinetic, elastPotential, the dissipations, gravWork and boundaryWork, minus the
	work done by gravity and by moving walls or facets), ``total`` (their sum), ``externalWork`` (|gravWork| +
	|boundaryWork|) and ``imbalance``: (total - reference) / externalWork, 0 for a run that conserves energy (None without
	external work). `reference`: O.energy.total() when tracking started (:func:`startEnergyTracking`)."""
	terms = {name: float(value) for name, value in O.energy.items()}
	total = float(O.energy.total())
	external = abs(terms.get('gravWork', 0.0)) + abs(terms.get('boundaryWork', 0.0))
	return {'terms': terms, 'total': total, 'externalWork': external, 'imbalance': (total - reference) / external if external > 0 else None}


def unbalancedForce():
	"""YADE's unbalanced force ratio [-] (mean resultant force on dynamic bodies / mean contact force), NaN without
	contacts (yade.utils.unbalancedForce)."""
	return utils.unbalancedForce()


def contactPairs(ids):
	"""Set of particle pairs (i, j), i < j, of `ids` touching with a non-zero normal force; contacts between members of
	two clumps count once per clump pair, contacts with other bodies (walls) are left out."""
	owner = {}
	for i in ids:
		body = O.bodies[i]
		owner[i] = i
		if body.isClump:
			owner.update((memberId, i) for memberId in body.shape.members)
	pairs = set()
	for contact in O.interactions:
		if not contact.isReal or contact.phys.normalForce.squaredNorm() == 0:
			continue
		first, second = owner.get(contact.id1), owner.get(contact.id2)
		if first is not None and second is not None and first != second:
			pairs.add((min(first, second), max(first, second)))
	return pairs


def coordinationNumber(ids):
	"""Mean number of particle-particle contacts per particle [-], 2 * pairs / len(ids) (see :func:`contactPairs`)."""
	return 2.0 * len(contactPairs(ids)) / len(ids) if ids else float('nan')


def orderParameters(axes, reference=(0, 0, 1)):
	"""Orientational order of unit axis vectors (M, 3).

	:return: dict ``orderParameter`` = <P2(cos theta)> = <(3 cos^2 theta - 1)/2> with theta the angle to `reference` (1: all
	   along it, -1/2: all perpendicular, 0: isotropic); ``nematicOrder``: the largest eigenvalue of the tensor
	   Q = <3/2 n n - 1/2 I> (1: all parallel, ~0 isotropic, independent of the reference); ``director``: its
	   eigenvector; ``directorTilt``: the director's angle to `reference` [deg].
	"""
	axes = np.asarray(axes, dtype=float)
	reference = np.asarray(reference, dtype=float) / np.linalg.norm(reference)
	cosines = axes @ reference
	q = 1.5 * np.einsum('ni,nj->ij', axes, axes) / len(axes) - 0.5 * np.eye(3)
	eigenvalues, eigenvectors = np.linalg.eigh(q)
	director = eigenvectors[:, -1]
	return {
	        'orderParameter': float(np.mean(1.5 * cosines**2 - 0.5)),
	        'nematicOrder': float(eigenvalues[-1]),
	        'director': [float(x) for x in director],
	        'directorTilt': math.degrees(math.acos(min(1.0, abs(float(director @ reference))))),
	}


def isParticle(body):
	"""Whether `body` is a particle: a super-ellipsoid or a sphere that is no clump member, or a clump."""
	return body is not None and not body.isClumpMember and (body.isClump or isinstance(body.shape, (Sphere, Superellipsoid)))


def particleIds():
	"""Ids of the scene's particles (:func:`isParticle`): super-ellipsoids, free spheres and clumps (not their members);
	walls, facets, boxes and other shapes left out."""
	return [body.id for body in O.bodies if isParticle(body)]


def _particles(ids):
	"""The particle bodies of `ids` (None: all); ValueError naming an id that is no particle, or when there is none."""
	if ids is None:
		bodies = [O.bodies[i] for i in particleIds()]
	else:
		bodies = []
		for i in ids:
			body = O.bodies[i] if isinstance(i, numbers.Integral) and 0 <= i < len(O.bodies) else None
			if not isParticle(body):
				raise ValueError("ids: body %r is no particle (a super-ellipsoid, a sphere that is no clump member, or a clump)" % (i,))
			bodies.append(body)
	if not bodies:
		raise ValueError("no particles (super-ellipsoids, spheres or clumps) %s" % ("in the scene" if ids is None else "in ids"))
	return bodies


def _owner(body):
	"""The body that moves as a whole: the clump of a clump member, else the body itself."""
	return O.bodies[body.clumpId] if body.isClumpMember else body


def _positiveVolume(volume, name='volume'):
	"""`volume` [m^3] as a float, finite and > 0; TypeError/ValueError naming `name` otherwise."""
	if isinstance(volume, bool) or not isinstance(volume, numbers.Real):
		raise TypeError("%s must be a number [m^3], got %r" % (name, volume))
	if not (math.isfinite(volume) and volume > 0):
		raise ValueError("%s must be finite and > 0 [m^3], got %r" % (name, volume))
	return float(volume)


def _defaultVolume(ids=None):
	"""The volume [m^3] of the measures that take none: the periodic cell's, else the box of :func:`aabbExtrema`."""
	if O.periodic:
		return float(O.cell.volume)
	lower, upper = aabbExtrema(ids=ids)
	return float(np.prod(np.array(upper) - np.array(lower)))


def bodyVolume(body):
	"""Volume [m^3] of a particle body: the exact :yref:`Superellipsoid.volume`, 4/3 pi r^3 for a sphere, and for a clump
	its mass over its material's density (the ellipsoid's volume 4/3 pi abc for a :func:`multisphere` clump, counted
	once however much its members overlap; the first member's material when the clump has none).

	:raise ValueError: for a body that is no particle, or a clump whose mass or density is not > 0.
	"""
	if not isParticle(body):
		raise ValueError("body %s is no particle (a super-ellipsoid, a sphere that is no clump member, or a clump)" % getattr(body, 'id', body))
	if isinstance(body.shape, Superellipsoid):
		return float(body.shape.volume())
	if not body.isClump:
		return 4.0 / 3.0 * math.pi * body.shape.radius**3
	material = body.material if body.material is not None else O.bodies[next(iter(body.shape.members))].material
	density = material.density if material is not None else float('nan')
	if not (body.state.mass > 0 and density > 0):
		raise ValueError("clump %d: its volume is its mass over its density, got mass %r kg, density %r kg/m^3" % (body.id, body.state.mass, density))
	return body.state.mass / density


def bodyExtents(body):
	"""(lower, upper) corners [m] of the axis-aligned box of a particle or clump member, from its exact shape: the
	support function of a super-ellipsoid along +-x, +-y, +-z (:func:`supportValues`), the radius of a sphere, the
	union of its members' boxes for a clump (the spheres themselves, which may reach a little beyond the ellipsoid a
	:func:`multisphere` clump represents)."""
	if body.isClump:
		corners = np.array([bodyExtents(O.bodies[i]) for i in body.shape.members])
		return corners[:, 0].min(axis=0), corners[:, 1].max(axis=0)
	centre = np.array(body.state.pos)
	if isinstance(body.shape, PolySuperellipsoid):
		return centre - _polyReach(body, -np.eye(3)), centre + _polyReach(body, np.eye(3))
	if isinstance(body.shape, Superellipsoid):
		rotation = np.array(body.state.ori.toRotationMatrix())
		reach = supportValues(np.repeat(rotation[None], 3, axis=0), np.array(body.shape.halfLengths), tuple(body.shape.shapeIndices), np.eye(3))
	elif isinstance(body.shape, Sphere):
		reach = np.full(3, body.shape.radius)
	else:
		raise ValueError("body %d: extents of a %s are not known (super-ellipsoids, spheres and clumps only)" % (body.id, type(body.shape).__name__))
	return centre - reach, centre + reach


def aabbExtrema(cutoff=0.0, centers=False, ids=None):
	"""Box enclosing the particles, as ``utils.aabbExtrema`` for spheres, from the exact extents of every particle
	(:func:`bodyExtents`): super-ellipsoids, spheres and clumps.

	:param float cutoff: fraction in [0, 1] of the box's size cut away, half at each side (as YADE).
	:param bool centers: the box of the particles' centres (a clump's centre, not its members').
	:param ids: particle ids (None: all, :func:`particleIds`).
	:return: (lower, upper) corners [m] as two Vector3.
	:raise ValueError: for a cutoff outside [0, 1], an id that is no particle, or a scene without particles.
	"""
	if isinstance(cutoff, bool) or not isinstance(cutoff, numbers.Real) or not 0.0 <= cutoff <= 1.0:
		raise ValueError("cutoff must be a number in [0, 1], got %r" % (cutoff,))
	bodies = _particles(ids)
	if centers:
		corners = np.array([[list(body.state.pos)] * 2 for body in bodies])
	else:
		corners = np.array([bodyExtents(body) for body in bodies])
	lower, upper = corners[:, 0].min(axis=0), corners[:, 1].max(axis=0)
	size = upper - lower
	return Vector3(*(lower + 0.5 * cutoff * size)), Vector3(*(upper - 0.5 * cutoff * size))


def porosity(volume=None, ids=None):
	"""Porosity [-] 1 - sum(V_p) / V from the particles' exact volumes V_p (:func:`bodyVolume`: clumps counted once,
	as their mass over their density), the counterpart of ``utils.porosity``. Every particle counts whole, also one
	that reaches outside the volume (:func:`voxelPorosity` counts only what is inside a box).

	:param float volume: V [m^3], > 0; None: the periodic cell's (``O.cell.volume``), else the box of :func:`aabbExtrema`.
	:param ids: particle ids (None: all, :func:`particleIds`).
	:raise ValueError: for a volume that is not finite and > 0, an id that is no particle, a scene without particles.
	"""
	volume = None if volume is None else _positiveVolume(volume)
	bodies = _particles(ids)
	volume = _defaultVolume(ids) if volume is None else volume
	return 1.0 - sum(bodyVolume(body) for body in bodies) / volume


VOXEL_BATCH = 1 << 21
"""Largest number of voxel centres tested at once (memory of the inside test: about 100 bytes each)."""


def _insideBody(body, points, shift, solid):
	"""Mask of the (M, 3) points [m] inside the particle `body` translated by `shift` [m] (its periodic image)."""
	if body.isClump and solid:
		inside = np.zeros(len(points), dtype=bool)
		for memberId in body.shape.members:
			inside |= _insideBody(O.bodies[memberId], points, shift, True)
		return inside
	points = points - shift
	if isinstance(body.shape, Sphere):
		return ((points - np.array(body.state.pos))**2).sum(axis=1) < body.shape.radius**2
	return insideParticle(body, points)


def _imageShifts(lower, upper, boxLower, boxUpper):
	"""Translations [m] of the periodic images of a particle with box boxLower-boxUpper that meet lower-upper (the
	particle's own, zero, outside periodic cells)."""
	if not O.periodic:
		return [np.zeros(3)] if np.all(boxUpper > lower) and np.all(boxLower < upper) else []
	cell = np.array(O.cell.hSize)
	inverse = np.linalg.inv(cell)
	centre = 0.5 * (boxLower + boxUpper)
	corners = np.array([[(lower, upper)[(k >> axis) & 1][axis] for axis in range(3)] for k in range(8)])
	fractions = (corners - centre) @ inverse.T
	ranges = [range(int(math.floor(fractions[:, k].min())) - 1, int(math.ceil(fractions[:, k].max())) + 2) for k in range(3)]
	shifts = []
	for n in np.array(np.meshgrid(*ranges, indexing='ij')).reshape(3, -1).T:
		shift = cell @ n
		if np.all(boxUpper + shift > lower) and np.all(boxLower + shift < upper):
			shifts.append(shift)
	return shifts


def voxelPorosity(resolution=200, lower=None, upper=None, solid=True, ids=None):
	"""Porosity [-] of the box lower-upper: the fraction of its voxels (resolution^3 of them, resolution along each
	edge) whose centre lies in no particle, by the particles' exact inside tests (:func:`insideParticle`: Barr's
	inside-outside function of a super-ellipsoid), the counterpart of ``utils.voxelPorosity``. Parts of particles
	outside the box are not counted; in a periodic cell the particles' images are. The error falls as the voxels
	shrink (about as 1/resolution).

	:param int resolution: voxels along each edge of the box, >= 1 (memory: resolution^3 bytes).
	:param lower, upper: corners of the box [m], upper > lower on every axis; None: the box of :func:`aabbExtrema` (the
	   periodic cell when it is an axis-aligned box, whose particles' images then fill it).
	:param bool solid: a clump's member spheres (the space the clump fills); False: the ellipsoid a :func:`multisphere`
	   clump represents, whose volume :func:`porosity` counts. Super-ellipsoids and spheres are the same either way.
	:param ids: particle ids (None: all, :func:`particleIds`).
	:raise ValueError, TypeError: on a resolution that is no integer >= 1, a box that is empty or not finite, an id
	   that is no particle, a scene without particles.
	"""
	if isinstance(resolution, bool) or not isinstance(resolution, numbers.Integral) or resolution < 1:
		raise ValueError("resolution must be an integer >= 1 (voxels along each edge), got %r" % (resolution,))
	bodies = _particles(ids)
	if lower is None and upper is None and O.periodic:
		cell = np.array(O.cell.hSize)
		if np.abs(cell - np.diag(np.diag(cell))).max() > 0:
			raise ValueError("the periodic cell is not an axis-aligned box: give lower and upper")
		lower, upper = np.zeros(3), np.diag(cell).copy()
	elif lower is None or upper is None:
		box = aabbExtrema(ids=ids)
		lower = np.array(box[0]) if lower is None else lower
		upper = np.array(box[1]) if upper is None else upper
	lower, upper = np.array([float(x) for x in lower]), np.array([float(x) for x in upper])
	if lower.shape != (3,) or upper.shape != (3,) or not (np.all(np.isfinite(lower)) and np.all(np.isfinite(upper)) and np.all(upper > lower)):
		raise ValueError("lower and upper must be finite 3-vectors [m] with upper > lower on every axis, got %r, %r" % (list(lower), list(upper)))
	n = int(resolution)
	step = (upper - lower) / n
	covered = np.zeros((n, n, n), dtype=bool)
	for body in bodies:
		boxLower, boxUpper = bodyExtents(body)
		if O.periodic:
			wrapped = np.array(O.cell.wrap(body.state.pos)) - np.array(body.state.pos)
			boxLower, boxUpper = boxLower + wrapped, boxUpper + wrapped
		else:
			wrapped = np.zeros(3)
		for image in _imageShifts(lower, upper, boxLower, boxUpper):
			first = np.clip(np.ceil((boxLower + image - lower) / step - 0.5).astype(int), 0, n)
			last = np.clip(np.floor((boxUpper + image - lower) / step - 0.5).astype(int) + 1, 0, n)
			if np.any(last <= first):
				continue
			axes = [lower[k] + step[k] * (np.arange(first[k], last[k]) + 0.5) for k in range(3)]
			slab = max(1, VOXEL_BATCH // (len(axes[1]) * len(axes[2])))
			for start in range(0, len(axes[0]), slab):
				part = axes[0][start:start + slab]
				points = np.stack(np.meshgrid(part, axes[1], axes[2], indexing='ij'), axis=-1).reshape(-1, 3)
				inside = _insideBody(body, points, wrapped + image, solid).reshape(len(part), len(axes[1]), len(axes[2]))
				covered[first[0] + start:first[0] + start + len(part), first[1]:last[1], first[2]:last[2]] |= inside
	return 1.0 - float(np.count_nonzero(covered)) / covered.size


def _isBoundarySide(body):
	"""Whether a contact's body is a boundary (no particle and no clump member: a wall, facet or box)."""
	return not (body.isClumpMember or isParticle(body))


def _contacts(boundaries):
	"""The real contacts with a SuperellipsoidGeom-like geometry (normal, contactPoint, branch vectors) and forces,
	those with a boundary only if `boundaries`: (interaction, body1, body2, boundary1, boundary2)."""
	for contact in O.interactions:
		if not contact.isReal:
			continue
		first, second = O.bodies[contact.id1], O.bodies[contact.id2]
		boundary1, boundary2 = _isBoundarySide(first), _isBoundarySide(second)
		if (boundary1 and boundary2) or (not boundaries and (boundary1 or boundary2)):
			continue
		yield contact, first, second, boundary1, boundary2


def fabricTensor(lower=None, upper=None, boundaries=False):
	"""Fabric tensor F = 1/N sum n n^T [-] of the contact normals n (Satake 1982), the counterpart of
	``utils.fabricTensor``: its trace is 1, its eigenvectors are the principal directions of the contact network.
	Every real contact counts once, also each member contact of a clump.

	:param lower, upper: corners [m] of a box: only contacts whose contact point is inside it (boundary included)
	   count; None: all.
	:param bool boundaries: count the contacts with walls, facets and boxes too (``utils.fabricTensor`` counts them).
	:return: F as a (3, 3) numpy array.
	:raise ValueError: when no contact counts, or for one corner without the other.
	"""
	if (lower is None) != (upper is None):
		raise ValueError("give both lower and upper, or neither")
	box = None if lower is None else (np.array([float(x) for x in lower]), np.array([float(x) for x in upper]))
	total, count = np.zeros((3, 3)), 0
	for contact, _, _, _, _ in _contacts(boundaries):
		if box is not None:
			point = np.array(contact.geom.contactPoint)
			if np.any(point < box[0]) or np.any(point > box[1]):
				continue
		normal = np.array(contact.geom.normal)
		total += np.outer(normal, normal)
		count += 1
	if count == 0:
		raise ValueError("no contact %sto make a fabric tensor of" % ("in the box " if box is not None else ""))
	return total / count


def stress(volume=None, boundaries=True):
	"""Love-Weber mean stress [Pa] of the particles, sigma_ij = 1/V sum_p sum_c f_i (x_c - x_p)_j over each particle p
	and the forces f that its contacts c exert on it (negative in compression, as ``utils.getStress``), with the
	centre x_p of the particle as a whole (a clump's, not its member's). A contact between two particles adds
	f_i l_j with f the force on particle 2 and l = x_1 - x_2 the branch between their centres (images in a periodic
	cell), as YADE's; a contact with a boundary (wall, facet, box) adds the force on the particle times the arm from the
	particle's centre to the contact point, where ``utils.getStress`` takes the boundary body's position.

	:param float volume: V [m^3], > 0; None: the periodic cell's (``O.cell.volume``), else the volume of the box of
	   :func:`aabbExtrema` (the particles' own box; give the region's volume where one is known, e.g. a container's).
	:param bool boundaries: include the contacts with boundaries (without them, a bed in a container only has the
	   stress its particles transmit to each other).
	:return: sigma as a (3, 3) numpy array [Pa].
	:raise ValueError: for a volume that is not finite and > 0, or a scene without particles when the volume is None.
	"""
	volume = _defaultVolume() if volume is None else _positiveVolume(volume)
	cell = np.array(O.cell.hSize) if O.periodic else None
	total = np.zeros((3, 3))
	for contact, first, second, boundary1, boundary2 in _contacts(boundaries):
		force = np.array(contact.phys.normalForce + contact.phys.shearForce)  # on body 2; body 1 gets -force
		if not (boundary1 or boundary2):
			branch = np.array(_owner(first).state.pos) - np.array(_owner(second).state.pos)
			if cell is not None:
				branch -= cell @ np.array(contact.cellDist, dtype=float)
			total += np.outer(force, branch)
			continue
		body, side, onBody = (second, 2, force) if boundary1 else (first, 1, -force)
		branch = getattr(contact.geom, 'branch%d' % side, None)  # from the body's centre to the contact point
		if branch is None:  # a geometry of YADE's own functors: its contact point (in body 1's frame of images)
			branch = contact.geom.contactPoint - body.state.pos
			if side == 2 and cell is not None:
				branch -= Vector3(*(cell @ np.array(contact.cellDist, dtype=float)))
		total += np.outer(onBody, np.array(branch) + np.array(body.state.pos) - np.array(_owner(body).state.pos))
	return total / volume
