"""Clouds of non-overlapping particles of a size and shape distribution, and an insertion engine (a factory).

The plugin's counterparts of YADE's ``pack.SpherePack.makeCloud`` and ``SpheresFactory`` (LIGGGHTS ``fix insert/pack``
and ``fix insert/stream``), for super-ellipsoids (model 'se') and their multi-sphere clumps (model 'ms')::

	from superellipsoid import engines, criticalTimeStep, pack
	from yade import utils
	O.materials.append(FrictMat(density=2500, young=1e7, frictionAngle=0.5))
	O.bodies.append([utils.wall(0, axis=2, sense=1)] + [utils.wall(x, axis=a, sense=s) for a in (0, 1) for x, s in ((0, 1), (0.1, -1))])
	mix = [(3, (0.004, 0.002, 0.002), (2, 2)), (1, (0.003, 0.003, 0.003), (4, 4))]  # 3 ellipsoids : 1 rounded cube
	ids = pack.cloud((0, 0, 0), (0.1, 0.1, 0.05), 1000, mix, seed=7)  # a box filled with 1000 of them
	feed = pack.factory((0, 0, 0.15), (0.1, 0.1, 0.2), mix, rate=5000, total=300, velocity=(0, 0, -1), label='feed')
	O.engines = engines(gravity=(0, 0, -9.81)) + [feed]  # 300 more poured on top at 5000 per second
	O.dt = criticalTimeStep()
	O.run(12000, True); print(pack.Factory('feed').inserted, 'inserted,', pack.Factory('feed').failed, 'put off')

Placement (:func:`cloud`, and each burst of :func:`factory`) is random sequential addition: each particle gets a
random entry of the distribution (the weights count particles), a uniformly random orientation (uniform on SO(3): a
normalised quaternion of four normal deviates; one in which the particle cannot fit in the box at all is drawn again)
and then random centres, uniform in the box shrunk by the particle's exact extents along x, y, z (the support function
of the super-ellipsoid in that orientation, or its member spheres), until one overlaps nothing: neither the particles
placed before nor the super-ellipsoids and spheres (free ones and clump members) already in ``O.bodies``. Overlaps are
judged with the exact shapes:

* a cell list (cells of the largest bounding radius of the new parts, each listing the bodies centred up to two cells
  away) gives the neighbours;
* centres farther apart than the sum of the bounding radii (:yref:`Superellipsoid.boundingRadius`): apart;
* centres closer than the sum of the inscribed radii (the smallest half-length: the largest centred sphere inside a
  shape of shape indices >= 2): overlapping;
* otherwise :yref:`Superellipsoid.overlapDepth` (the contact solver's deepest points from a cold start, with the
  separating-axis fallback that never misses an overlap) must be 0; two spheres (sphere bodies, clump members,
  super-ellipsoids with a = b = c and s1 = s2 = 2) are compared by their radii.

A candidate that overlaps a few neighbours (at most PUSH_HITS inscribed spheres) is pushed away from them (the overlap
depths along the centre lines) up to PUSHES times before the next random centre: plain random sequential addition of
ellipsoids of aspect 2 jams near a solid fraction of 0.29 in a box of 15 particle lengths, the pushes take it to about
0.38 (denser beds come from settling or compressing a cloud). The orientations and the shape counts are those drawn,
whatever the pushes do; the centres are no longer exactly uniform. Walls, facets, boxes and bodies of other shapes are
ignored: the box must lie inside the container. Periodic images are not considered: in a periodic cell, keep the box
one particle size away from the cell's faces.

Cost: 10 000 ellipsoids of aspect 2 at a solid fraction of 0.1 or 0.3 take a few seconds, about half of it (at 0.3;
more at 0.1) in creating the bodies, i.e. in the construction of their Superellipsoid shapes; the same as 5-sphere
clumps take about 2.5 times as long, mostly in :func:`superellipsoid.multisphere`.
"""
import json
import math
import numbers

import numpy as np

from yade import O
from yade.minieigenHP import Quaternion, Vector3
from yade.wrapper import PyRunner, Sphere, Superellipsoid

from .bodies import _body, _material, _vector, polySuperellipsoidShape, superellipsoid, superellipsoidShape
from .measures import shapeReach
from .multisphere import multisphere, multisphereMembers

MODELS = ('se', 'ms')
"""The particle models: 'se' super-ellipsoid bodies, 'ms' multi-sphere clumps approximating ellipsoids."""

CHUNK = 256
"""Random centres drawn at a time."""

MAX_CELLS = 1000000
"""Most cells of the cell list (larger cells in a large, sparse box) [-]."""

PUSHES = 4
"""Times an overlapping candidate is pushed away from its overlaps before the next random centre."""

PUSH_HITS = 3
"""Only a candidate whose inscribed spheres overlap at most this many others is pushed."""

PUSH_FACTOR = 1.2
"""The push: this times the sum of the overlap depths along the centre lines [-]."""

TAG_PREFIX = 'superellipsoid.pack.factory.'
"""Prefix of the ``O.tags`` key where a factory keeps its settings and counters (saved with the scene)."""


def _box(lower, upper):
	"""lower, upper as numpy arrays of 3 finite floats with lower < upper; ValueError naming the argument."""
	try:
		lo, up = np.array(_vector(lower, 3, 'lower')), np.array(_vector(upper, 3, 'upper'))
	except TypeError as error:
		raise ValueError(str(error)) from None
	if not np.all(lo < up):
		raise ValueError("lower must be below upper in x, y and z, got lower=%r, upper=%r" % (tuple(lo), tuple(up)))
	return lo, up


def _positiveInteger(value, name, allowZero=True, allowNone=False):
	"""An int from an integral value (bool refused), >= 0 (or > 0); ValueError naming `name` otherwise."""
	if value is None and allowNone:
		return None
	if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < (0 if allowZero else 1):
		raise ValueError("%s must be an integer >= %d, got %r" % (name, 0 if allowZero else 1, value))
	return int(value)


def _positiveFloat(value, name, allowNone=False):
	"""A finite float > 0; ValueError naming `name` otherwise (None passes when allowed)."""
	if value is None and allowNone:
		return None
	try:
		x = float(value)
	except (TypeError, ValueError):
		raise ValueError("%s must be a number > 0, got %r" % (name, value)) from None
	if isinstance(value, bool) or not (math.isfinite(x) and x > 0):
		raise ValueError("%s must be a finite number > 0, got %r" % (name, value))
	return x


class _Shape:
	"""One entry of the distribution: its weight, geometry and, for 'ms', the member spheres in the local frame."""

	def __init__(self, index, entry, model, nSpheres):
		where = 'shapes[%d]' % index
		if isinstance(entry, (str, bytes)) or not hasattr(entry, '__len__') or len(entry) != 3:
			raise ValueError("%s must be (weight, halfLengths, shapeIndices), got %r" % (where, entry))
		weight, halfLengths, shapeIndices = entry
		self.weight = _positiveFloat(weight, where + ' weight')
		self.poly = hasattr(halfLengths, '__len__') and not isinstance(halfLengths, (str, bytes)) and len(halfLengths) == 6
		try:
			self.shape = polySuperellipsoidShape(halfLengths, shapeIndices) if self.poly else superellipsoidShape(halfLengths, shapeIndices)
		except (TypeError, ValueError) as error:
			raise ValueError("%s: %s" % (where, error)) from None
		self.halfLengths = np.array([float(h) for h in halfLengths]) if self.poly else np.array(self.shape.halfLengths)
		self.shapeIndices = tuple(float(s) for s in self.shape.shapeIndices)
		self.isSphere = bool(self.shape.isSphere())
		self.volume = self.shape.volume()
		self.model = model
		if model == 'ms':
			if self.poly:
				raise ValueError("%s: model 'ms' approximates ellipsoids, not poly-super-ellipsoids (six half-lengths)" % where)
			if self.shapeIndices != (2.0, 2.0):
				raise ValueError("%s: model 'ms' approximates ellipsoids, shapeIndices must be (2, 2), got %r" % (where, shapeIndices))
			self.nSpheres = 1 if self.isSphere else nSpheres
			centres, radii = multisphereMembers(self.halfLengths, self.nSpheres)
			self.memberCentres, self.memberRadii = centres, [float(r) for r in radii]
			self.radius = float((np.linalg.norm(centres, axis=1) + radii).max())  # of the whole clump
			self.partRadius = float(radii.max())
		else:
			self.nSpheres = 0
			self.radius = self.partRadius = float(self.shape.boundingRadius())
		# a ball about the centre inside the shape: about the point where a poly-super-ellipsoid's pieces meet, each
		# piece holds the ball of its smallest half-length
		self.inscribed = float(self.shape.smallestHalfLength() - (self.shape.octantOrigin().norm() if self.poly else 0))

	def describe(self):
		"""(halfLengths, shapeIndices) as lists, for messages and a factory's saved settings."""
		return [list(map(float, self.halfLengths)), list(self.shapeIndices)]

	def poses(self, rng, count, room):
		"""`count` uniformly random orientations in which the particle fits in a box of edges `room` [m] (others are
		drawn again): a list of ((w, x, y, z), half-extents along x, y, z [m], member offsets [m] or None)."""
		q = _randomQuaternions(rng, count)
		poses = [None] * count
		for attempt in range(1000):
			rotation = _rotationMatrices(q)
			if self.model == 'ms':
				offsets = np.einsum('bij,mj->bmi', rotation, self.memberCentres)
				extents = (np.abs(offsets) + np.array(self.memberRadii)[None, :, None]).max(axis=1)
			elif self.poly:
				offsets, extents = None, self._polyExtents(q)
			else:
				offsets, extents = None, supportExtents(rotation, self.halfLengths, self.shapeIndices)
			fits = (2 * extents <= room[None, :]).all(axis=1)
			missing = [n for n in range(count) if poses[n] is None]
			for m, n in enumerate(missing):
				if fits[m]:
					poses[n] = (q[m].tolist(), extents[m].tolist(), offsets[m].tolist() if offsets is not None else None)
			if all(p is not None for p in poses):
				return poses
			q = _randomQuaternions(rng, sum(1 for p in poses if p is None))
		raise ValueError("shapes: %r does not fit in the box (edges %r m) in 1000 random orientations" % (self.describe(), tuple(room)))

	def _polyExtents(self, q):
		"""The larger of a poly-super-ellipsoid's extents towards +axis and -axis for each orientation (rows w, x, y, z):
		the box of that half-size about the centre holds it."""
		axes = np.vstack([np.eye(3), -np.eye(3)])
		reach = np.array([shapeReach(self.shape, Quaternion(w, x, y, z), axes) for w, x, y, z in q])
		return np.maximum(reach[:, :3], reach[:, 3:])


def _randomQuaternions(rng, count):
	"""(count, 4) unit quaternions (w, x, y, z), w >= 0, uniform on SO(3): normalised 4D normal deviates."""
	q = rng.standard_normal((count, 4))
	q /= np.linalg.norm(q, axis=1)[:, None]
	q[q[:, 0] < 0] *= -1.0
	return q


def _rotationMatrices(q):
	"""(M, 3, 3) local-to-global rotation matrices of (M, 4) unit quaternions (w, x, y, z)."""
	w, x, y, z = np.asarray(q, dtype=float).T
	rotation = np.empty((len(w), 3, 3))
	rotation[:, 0, 0], rotation[:, 0, 1], rotation[:, 0, 2] = 1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)
	rotation[:, 1, 0], rotation[:, 1, 1], rotation[:, 1, 2] = 2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)
	rotation[:, 2, 0], rotation[:, 2, 1], rotation[:, 2, 2] = 2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)
	return rotation


def supportExtents(rotations, halfLengths, shapeIndices):
	"""Exact half-extents [m] along the global x, y, z axes of super-ellipsoids in the given orientations.

	:param rotations: (M, 3, 3) local-to-global rotation matrices.
	:param halfLengths: (a, b, c) [m]; :param shapeIndices: (s1, s2) of :yref:`Superellipsoid`.
	:return: (M, 3) array: the support function h(e_k) = ||(||(a n_x, b n_y)||_q2, c n_z)||_q1 with n = R^T e_k the axis in
	   the local frame and 1/s + 1/q = 1 (the dual of the nested norm whose unit sphere is the surface).
	"""
	local = np.abs(np.asarray(rotations, dtype=float)) * np.asarray(halfLengths, dtype=float)[None, None, :]  # row k: R^T e_k scaled
	q1, q2 = (s / (s - 1.0) for s in shapeIndices)
	inPlane = (local[:, :, 0]**q2 + local[:, :, 1]**q2)**(1.0 / q2)
	return (inPlane**q1 + local[:, :, 2]**q1)**(1.0 / q1)


class _Distribution:
	"""The validated arguments shared by :func:`cloud` and :func:`factory`."""

	def __init__(self, lower, upper, shapes, model, nSpheres, material, maxAttempts):
		self.lower, self.upper = _box(lower, upper)
		if model not in MODELS:
			raise ValueError("model must be one of %r, got %r" % (MODELS, model))
		self.model = model
		self.nSpheres = _positiveInteger(nSpheres, 'nSpheres', allowZero=False)
		if isinstance(shapes, (str, bytes)) or not hasattr(shapes, '__len__') or len(shapes) == 0:
			raise ValueError("shapes must be a non-empty list of (weight, halfLengths, shapeIndices), got %r" % (shapes,))
		self.shapes = [_Shape(i, entry, model, self.nSpheres) for i, entry in enumerate(shapes)]
		weights = np.array([s.weight for s in self.shapes])
		self.weights = weights / weights.sum()
		self.maxAttempts = _positiveInteger(maxAttempts, 'maxAttempts', allowZero=False)
		try:
			self.material = _material(material)
		except (TypeError, IndexError, KeyError, ValueError) as error:
			raise ValueError("material: %s" % (error,)) from None
		if not (math.isfinite(self.material.density) and self.material.density > 0):
			raise ValueError("material: density must be finite and > 0 [kg/m^3], got %r" % (self.material.density,))
		for s in self.shapes:
			if not np.all(self.upper - self.lower >= 2 * s.inscribed):  # not even its inscribed sphere fits
				raise ValueError(
				        "shapes: %r does not fit in the box lower=%r, upper=%r in any orientation" %
				        (s.describe(), tuple(self.lower), tuple(self.upper))
				)

	def mass(self, shape):
		"""Mass [kg] of one particle of the _Shape (the super-ellipsoid's, or the ellipsoid's for a clump)."""
		return shape.volume * self.material.density


class _Placer:
	"""Random sequential addition into a box against a cell list of spheres and super-ellipsoids.

	The cell list: cells of the largest bounding radius R of the new parts (a super-ellipsoid, or a member sphere of a
	clump); each cell keeps the entries (spheres and super-ellipsoids of bounding radius <= R) centred in it and in the
	cells up to two away, so that one look-up gives every entry that a new part can touch. Larger entries (bodies of
	the scene) are in a list compared with every candidate."""

	def __init__(self, distribution, rng):
		self.d, self.rng = distribution, rng
		self.reach = max(s.partRadius for s in distribution.shapes)
		lower, upper = distribution.lower - self.reach, distribution.upper + self.reach
		self.size = max(self.reach, float(np.prod(upper - lower) / MAX_CELLS)**(1.0 / 3.0))
		self.inverse = 1.0 / self.size
		self.origin = [float(c) - 2.5 * self.size for c in lower]  # two cells of margin around the reach of the box
		nx, ny, nz = (int(math.ceil((u - l) * self.inverse)) + 5 for l, u in zip(lower, upper))
		self.strides = (ny * nz, nz)
		self.cells = [None] * (nx * ny * nz)
		self.around = [a * ny * nz + b * nz + c for a in range(-2, 3) for b in range(-2, 3) for c in range(-2, 3)]
		self.big = []
		self.shape, self.vector, self.orientation = [], [], []
		self.sphereShapes = {}
		self.uniforms = []
		self.attempts = 0

	def sphereShape(self, radius):
		"""A sphere as a Superellipsoid (radius, radius, radius; s = 2), for overlapDepth against super-ellipsoids."""
		shape = self.sphereShapes.get(radius)
		if shape is None:
			shape = self.sphereShapes[radius] = Superellipsoid(halfLengths=Vector3(radius, radius, radius), shapeIndices=(2, 2))
		return shape

	def add(self, position, outer, inner, shape=None, vector=None, orientation=None):
		"""Index a sphere (shape None; outer = inner = radius) or a super-ellipsoid (its Superellipsoid, centre as a
		Vector3 and Quaternion) at a position (3 floats) [m] with bounding and inscribed radii outer, inner [m]."""
		lower, upper = self.d.lower, self.d.upper
		x, y, z = position
		if (
		        x + outer < lower[0] or y + outer < lower[1] or z + outer < lower[2] or x - outer > upper[0] or y - outer > upper[1] or
		        z - outer > upper[2]
		):
			return  # the new particles lie inside the box: this one cannot reach them
		entry = (x, y, z, outer, inner, len(self.shape))
		self.shape.append(shape)
		self.vector.append(vector)
		self.orientation.append(orientation)
		if outer > self.reach:
			self.big.append(entry)
			return
		cells = self.cells
		index = self.index(x, y, z)
		for offset in self.around:
			cell = cells[index + offset]
			if cell is None:
				cells[index + offset] = [entry]
			else:
				cell.append(entry)

	def index(self, x, y, z):
		"""Index into self.cells of the cell of a point within the reach of the box [m]."""
		f, o, (sx, sy) = self.inverse, self.origin, self.strides
		return int((x - o[0]) * f) * sx + int((y - o[1]) * f) * sy + int((z - o[2]) * f)

	def addScene(self):
		"""Index the super-ellipsoids and spheres (free and clump members) of O.bodies that reach into the box."""
		for b in O.bodies:
			if b is None:
				continue
			shape = b.shape
			if isinstance(shape, Superellipsoid):
				pos = b.state.pos
				if shape.isSphere():
					r = shape.halfLengths[0]
					self.add((pos[0], pos[1], pos[2]), r, r)
				else:
					self.add(
					        (pos[0], pos[1], pos[2]), shape.boundingRadius(), shape.smallestHalfLength(), shape, Vector3(pos),
					        Quaternion(b.state.ori)
					)
			elif isinstance(shape, Sphere):
				pos = b.state.pos
				self.add((pos[0], pos[1], pos[2]), shape.radius, shape.radius)

	def scan(self, position, outer, inner, maxCore):
		"""The entries whose bounding spheres meet the sphere of radius outer [m] at position (3 floats) [m]: lists core
		and other of (entry, squared centre distance [m^2], entry's centre x, y, z [m], bounding and inscribed radii
		[m]), core those whose inscribed spheres meet that of radius inner too (for two spheres: the spheres
		themselves); None as soon as core would hold more than maxCore."""
		x, y, z = position
		entries = self.cells[self.index(x, y, z)] or ()
		core, other = [], []
		for group in (entries, self.big) if self.big else (entries,):
			for px, py, pz, po, pi, e in group:
				dx, dy, dz = x - px, y - py, z - pz
				d2 = dx * dx + dy * dy + dz * dz
				reach = outer + po
				if d2 >= reach * reach:
					continue
				reach = inner + pi
				if d2 < reach * reach:
					if len(core) == maxCore:
						return None
					core.append((e, d2, px, py, pz, po, pi))
				else:
					other.append((e, d2, px, py, pz, po, pi))
		return core, other

	def depth(self, point, outer, shape, vector, orientation, found):
		"""Exact overlap depth [m] of a sphere (shape None, radius outer) or a super-ellipsoid (shape at Vector3 vector
		with Quaternion orientation) at point (3 floats) with an entry found by :meth:`scan`; 0 if apart."""
		e, d2, px, py, pz, po, pi = found
		other = self.shape[e]
		if shape is None and other is None:
			return max(0.0, outer + po - math.sqrt(d2))
		if shape is None:
			return self.sphereShape(outer).overlapDepth(Vector3(*point), Quaternion.Identity, other, self.vector[e], self.orientation[e])
		if other is None:
			return shape.overlapDepth(vector, orientation, self.sphereShape(po), Vector3(px, py, pz), Quaternion.Identity)
		return shape.overlapDepth(vector, orientation, other, self.vector[e], self.orientation[e])

	def test(self, centre, s, offsets, orientation, maxCore):
		"""Whether the particle of _Shape s at centre (3 floats) [m] (with its Quaternion orientation; for 'ms' its
		members at `offsets` [m] from the centre) overlaps nothing: (True, None); else (False, a displacement [m] away
		from its overlaps: over the overlapping pairs, the depth along the centre line, averaged over the overlapping
		parts), or (False, None) when a part's inscribed sphere overlaps more than maxCore others (with maxCore 0: at
		the first overlap)."""
		if s.model == 'ms':
			parts = [((centre[0] + o[0], centre[1] + o[1], centre[2] + o[2]), r, r) for o, r in zip(offsets, s.memberRadii)]
			shape = vector = None
		else:
			parts = [(centre, s.radius, s.radius if s.isSphere else s.inscribed)]
			shape = None if s.isSphere else s.shape
			vector = None
		scans = []
		for point, outer, inner in parts:
			found = self.scan(point, outer, inner, maxCore)
			if found is None:
				return False, None
			scans.append(found)
		move, touched = [0.0, 0.0, 0.0], 0
		for (point, outer, inner), (core, other) in zip(parts, scans):
			hits = []
			for found in core:
				if shape is None and self.shape[found[0]] is None:  # two spheres
					hits.append((outer + found[5] - math.sqrt(found[1]), found))
				else:
					if vector is None and shape is not None:
						vector = Vector3(*centre)
					hits.append(
					        (
					                max(
					                        self.depth(point, outer, shape, vector, orientation, found),
					                        inner + found[6] - math.sqrt(found[1])
					                ), found
					        )
					)
			for found in other:
				if shape is not None and vector is None:
					vector = Vector3(*centre)
				depth = self.depth(point, outer, shape, vector, orientation, found)
				if depth > 0:
					if maxCore == 0 and not core:
						return False, None
					hits.append((depth, found))
			if hits:
				touched += 1
				for depth, found in hits:
					distance = math.sqrt(found[1])
					if distance > 0:
						for k in range(3):
							move[k] += depth * (point[k] - found[2 + k]) / distance
					else:
						move[0] += depth
		if touched == 0:
			return True, None
		return False, [m / touched for m in move]

	def accept(self, centre, s, offsets, orientation):
		"""Index the new particle's parts."""
		if s.model == 'ms':
			for o, r in zip(offsets, s.memberRadii):
				self.add((centre[0] + o[0], centre[1] + o[1], centre[2] + o[2]), r, r)
		elif s.isSphere:
			self.add(centre, s.radius, s.radius)
		else:
			self.add(centre, s.radius, s.inscribed, s.shape, Vector3(*centre), orientation)

	def place(self, shapeIndex, pose, maxAttempts):
		"""Try up to maxAttempts random centres for a particle of the shape in a pose from :meth:`_Shape.poses`; on
		success index it and return its centre (3 floats) [m], else None.

		Each candidate centre is uniform in the box shrunk by the particle's extents. One that overlaps nothing is
		taken; one whose parts' inscribed spheres overlap at most PUSH_HITS others is pushed away from its overlaps
		(the depths along the centre lines, times PUSH_FACTOR) up to PUSHES times, within the box."""
		s = self.d.shapes[shapeIndex]
		q, extents, offsets = pose
		lo = [self.d.lower[k] + extents[k] for k in range(3)]
		width = [self.d.upper[k] - extents[k] - lo[k] for k in range(3)]
		orientation = Quaternion(*q)
		uniforms = self.uniforms
		for _ in range(maxAttempts):
			if not uniforms:
				uniforms.extend(self.rng.random((CHUNK, 3)).tolist())
				uniforms.reverse()
			u = uniforms.pop()
			centre = [lo[0] + u[0] * width[0], lo[1] + u[1] * width[1], lo[2] + u[2] * width[2]]
			self.attempts += 1
			free, move = self.test(centre, s, offsets, orientation, PUSH_HITS if PUSHES else 0)
			for _ in range(PUSHES if move is not None else 0):
				centre = [min(lo[k] + width[k], max(lo[k], centre[k] + PUSH_FACTOR * move[k])) for k in range(3)]
				free, move = self.test(centre, s, offsets, orientation, PUSH_HITS)
				if free or move is None:
					break
			if free:
				self.accept(centre, s, offsets, orientation)
				return centre
		return None

	def build(self, shapeIndex, centre, q, color, velocity=None):
		"""Append the particle to O.bodies; return its id (the clump's for 'ms')."""
		s, d = self.d.shapes[shapeIndex], self.d
		orientation = Quaternion(*q)
		if d.model == 'ms':
			clumpId = multisphere(centre, s.halfLengths, s.nSpheres, orientation=orientation, material=d.material, color=color)
			if velocity is not None:
				clump = O.bodies[clumpId]
				clump.state.vel = velocity
				for memberId in clump.shape.members:
					O.bodies[memberId].state.vel = velocity
			return clumpId
		if s.poly:
			body = _body(polySuperellipsoidShape(s.halfLengths, s.shapeIndices), centre, orientation, d.material, False, color, False, 1)
		else:
			body = superellipsoid(centre, s.halfLengths, s.shapeIndices, orientation=orientation, material=d.material, color=color)
		if velocity is not None:
			body.state.vel = velocity
		return O.bodies.append(body)


def cloud(lower, upper, count, shapes, seed=1, model='se', nSpheres=5, material=-1, maxAttempts=5000):
	"""Append `count` non-overlapping particles with random shapes, orientations and positions inside a box.

	:param Vector3 lower: lower corner of the box [m].
	:param Vector3 upper: upper corner of the box [m], above `lower` along x, y and z; every particle lies wholly
	   inside the box.
	:param int count: number of particles, >= 0.
	:param shapes: the number-weighted distribution: a non-empty list of ``(weight, halfLengths, shapeIndices)``, weight
	   > 0 [-] (normalised: the fraction of the particles of that entry is weight / sum of the weights), halfLengths
	   (a, b, c) [m] and shapeIndices (s1, s2) [-] as in :func:`superellipsoid.superellipsoid` (2 to 10); six
	   halfLengths (+x, -x, +y, -y, +z, -z) make poly-super-ellipsoids (:func:`superellipsoid.polySuperellipsoid`, the
	   orientations those of their body frames; model 'se' only).
	:param int seed: seed of the random generator (numpy's default); the same seed and scene give the same cloud.
	:param str model: 'se' (super-ellipsoid bodies) or 'ms' (clumps of `nSpheres` spheres built by
	   :func:`superellipsoid.multisphere`, ellipsoids only: shapeIndices (2, 2); a sphere entry gets one sphere).
	:param int nSpheres: member spheres per clump for model 'ms', >= 1.
	:param material: as in ``yade.utils.sphere``: id, label, Material instance or callable (-1: the last defined, or
	   a default FrictMat); its density must be > 0 [kg/m^3].
	:param int maxAttempts: random candidates tried for one particle before the box counts as full.
	:return: list of the new body ids (clump ids for 'ms'), in the order of the draws.
	:raise ValueError: on bad input (naming the argument), or when a particle finds no place after maxAttempts
	   candidates: the message says how many fitted, and nothing is added to the scene (the bodies are appended only
	   when all have a place).

	Overlaps are judged with the exact shapes against each other and against the super-ellipsoids and spheres already in
	O.bodies; walls, facets and boxes are ignored. The module docstring gives the method, its reach (solid fractions up
	to about 0.38 for ellipsoids of aspect 2) and its cost (10 000 particles at a solid fraction of 0.3 in a few
	seconds). The particles are placed largest first (by volume), which lets large ones of a mixture find room, and
	appended in the order of their draws.
	"""
	d = _Distribution(lower, upper, shapes, model, nSpheres, material, maxAttempts)
	count = _positiveInteger(count, 'count')
	seed = _positiveInteger(seed, 'seed')
	rng = np.random.default_rng(seed)
	drawn = rng.choice(len(d.shapes), size=count, p=d.weights) if count else np.zeros(0, dtype=int)
	colors = rng.random((count, 3))
	poses = [None] * count
	for k, shape in enumerate(d.shapes):
		mine = [n for n in range(count) if drawn[n] == k]
		for n, pose in zip(mine, shape.poses(rng, len(mine), d.upper - d.lower) if mine else []):
			poses[n] = pose
	order = sorted(range(count), key=lambda n: -d.shapes[drawn[n]].volume)
	placer = _Placer(d, rng)
	placer.addScene()
	centres = [None] * count
	for fitted, n in enumerate(order):
		centres[n] = placer.place(int(drawn[n]), poses[n], d.maxAttempts)
		if centres[n] is None:
			raise ValueError(
			        "cloud: only %d of the count=%d particles fitted in the box lower=%r, upper=%r (shapes[%d] %r found no place in "
			        "maxAttempts=%d candidates; the particles are placed largest first); nothing was added to the scene" %
			        (fitted, count, tuple(d.lower), tuple(d.upper), drawn[n], d.shapes[drawn[n]].describe(), d.maxAttempts)
			)
	return [placer.build(int(drawn[n]), centres[n], poses[n][0], Vector3(*colors[n])) for n in range(count)]


def factory(
        lower,
        upper,
        shapes,
        rate=None,
        massRate=None,
        total=None,
        totalMass=None,
        velocity=(0, 0, 0),
        model='se',
        nSpheres=5,
        material=-1,
        iterPeriod=100,
        seed=1,
        maxAttempts=100,
        label='particleFactory'
):
	"""An insertion engine for ``O.engines``: a PyRunner that pours particles of a distribution into a box at a rate.

	Every `iterPeriod` steps (and at its first step) it inserts as many particles as the rate asks for since its last
	burst (``rate * (O.time - startTime)`` in all, the remainder carried from burst to burst; the first burst inserts one
	period's worth), each placed as :func:`cloud` places them (random entry of the distribution, uniformly random
	orientation, wholly inside the box, overlapping no super-ellipsoid or sphere of the scene, judged with the exact
	shapes) and given the initial velocity. A particle that finds no place in `maxAttempts` candidates ends the burst; it
	is counted in ``Factory(label).failed`` and tried again at the next burst, which then also inserts what is overdue.
	The insertion stops at `total` particles or once `totalMass` is reached (the last particle may exceed it by less than
	its own mass); the PyRunner is then marked dead.

	:param Vector3 lower: lower corner of the insertion box [m].
	:param Vector3 upper: upper corner of the insertion box [m], above `lower` along x, y and z.
	:param shapes: the number-weighted distribution ``[(weight, halfLengths [m], shapeIndices), ...]``, as in :func:`cloud`.
	:param float rate: number rate [1/s]; give either this or massRate.
	:param float massRate: mass rate [kg/s] (a particle's mass from the material's density: the super-ellipsoid's, or the
	   ellipsoid's for a clump).
	:param int total: number of particles after which the insertion stops; None: no limit by number.
	:param float totalMass: mass [kg] after which the insertion stops; None: no limit by mass.
	:param Vector3 velocity: initial velocity of every inserted particle [m/s] (no spin); a clump's members get it too.
	:param str model: 'se' (super-ellipsoids) or 'ms' (clumps of :func:`superellipsoid.multisphere`), as in :func:`cloud`.
	:param int nSpheres: member spheres per clump for model 'ms', >= 1.
	:param material: as in :func:`cloud`; a Material instance not yet in O.materials is appended to it (the bursts refer
	   to it by id, and the scene saves it).
	:param int iterPeriod: steps between bursts, >= 1.
	:param int seed: seed of the random generator, whose state is kept between bursts.
	:param int maxAttempts: candidate centres tried per particle and burst.
	:param str label: the PyRunner's label (a Python identifier) and the factory's name for :class:`Factory`; one factory
	   per label and scene.
	:return: the configured :yref:`PyRunner`, to be added to ``O.engines`` (after the integrator, as any PyRunner: the
	   new bodies first move at the next step; YADE's collider takes appended bodies in at its next run).
	:raise ValueError: on bad input, naming the argument.

	The settings, the counters and the random generator's state are kept in ``O.tags`` (one JSON string under
	``superellipsoid.pack.factory.<label>``), not in a Python object: the PyRunner's command only names the label. So
	the factory is saved with the scene, and an ``O.save``'d scene goes on inserting after ``O.load`` in a fresh yade or
	in a yade-batch job without the script defining the factory again (a command that called a Python object kept in a
	module would survive ``O.save`` only if the script recreated that object); ``O.save`` and ``O.load`` in mid-insertion
	then continue it exactly as the uninterrupted run. Limits: the package must be importable where the scene is loaded;
	the PyRunner and its tag go together (an engine copied into another scene, or a scene whose tag was removed, raises
	KeyError at the next burst); each burst reads the whole of O.bodies in Python to find what reaches into the box, a
	cost proportional to the scene's size (choose `iterPeriod` accordingly for large scenes). The counters:
	``Factory(label)``.
	"""
	d = _Distribution(lower, upper, shapes, model, nSpheres, material, maxAttempts)
	if (rate is None) == (massRate is None):
		raise ValueError("give exactly one of rate [1/s] and massRate [kg/s], got rate=%r, massRate=%r" % (rate, massRate))
	rate = _positiveFloat(rate, 'rate', allowNone=True)
	massRate = _positiveFloat(massRate, 'massRate', allowNone=True)
	total = _positiveInteger(total, 'total', allowNone=True)
	totalMass = _positiveFloat(totalMass, 'totalMass', allowNone=True)
	try:
		velocity = list(_vector(velocity, 3, 'velocity'))
	except TypeError as error:
		raise ValueError(str(error)) from None
	iterPeriod = _positiveInteger(iterPeriod, 'iterPeriod', allowZero=False)
	seed = _positiveInteger(seed, 'seed')
	if not isinstance(label, str) or not label.isidentifier():
		raise ValueError("label must be a Python identifier (it names the PyRunner), got %r" % (label,))
	if TAG_PREFIX + label in O.tags.keys():
		raise ValueError("label: a factory labelled %r exists in this scene already; choose another label" % (label,))
	if d.material.id < 0:
		O.materials.append(d.material)  # so that the scene saves it and the bursts find it by id
	state = {
	        'lower': list(map(float, d.lower)),
	        'upper': list(map(float, d.upper)),
	        'shapes': [[float(s.weight)] + s.describe() for s in d.shapes],
	        'model': d.model,
	        'nSpheres': d.nSpheres,
	        'material': d.material.id,
	        'maxAttempts': d.maxAttempts,
	        'rate': rate,
	        'massRate': massRate,
	        'total': total,
	        'totalMass': totalMass,
	        'velocity': velocity,
	        'iterPeriod': iterPeriod,
	        'rng': np.random.default_rng(seed).bit_generator.state,
	        'inserted': 0,
	        'insertedMass': 0.0,
	        'failed': 0,
	        'bursts': 0,
	        'owed': 0.0,
	        'pending': None,
	        'startTime': None,
	        'lastTime': None,
	        'lastIds': [],
	        'done': False,
	}
	O.tags[TAG_PREFIX + label] = json.dumps(state)
	command = "__import__('superellipsoid.pack', fromlist=['Factory']).Factory(%r).burst()" % label
	return PyRunner(command=command, iterPeriod=iterPeriod, initRun=True, label=label)


class Factory:
	"""The counters of the factory labelled `label` in the current scene (made by :func:`factory`), read from ``O.tags``,
	so they follow ``O.load`` and ``O.reset``.

	:param str label: the factory's label.
	:raise KeyError: when the scene has no factory of that label.

	Counters (read-only attributes, read afresh from the scene at each access): ``inserted`` (particles inserted),
	``insertedMass`` [kg], ``failed`` (times a particle found no place in a burst and was put off to the next),
	``bursts`` (bursts run), ``done`` (the total is reached), ``startTime`` [s] (the rate counts from there: one period
	before the first burst; None before it), ``lastIds`` (ids of the bodies inserted at the last burst, clump ids for
	'ms'). The settings of :func:`factory`, likewise: ``lower``, ``upper`` [m], ``shapes`` (weights as given),
	``rate`` [1/s], ``massRate`` [kg/s], ``total``, ``totalMass`` [kg], ``velocity`` [m/s], ``model``, ``nSpheres``,
	``material`` (its id), ``iterPeriod``, ``maxAttempts``. :meth:`burst` runs one insertion (the PyRunner calls it).
	"""

	def __init__(self, label='particleFactory'):
		self.label = label
		self._state()

	def _state(self):
		key = TAG_PREFIX + self.label
		if key not in O.tags.keys():
			raise KeyError("no factory labelled %r in this scene (O.tags has no %r)" % (self.label, key))
		return json.loads(O.tags[key])

	def __getattr__(self, name):
		if name.startswith('_') or name == 'label':
			raise AttributeError(name)
		state = self._state()
		if name in state and name not in ('rng', 'owed', 'pending', 'lastTime'):
			return state[name]
		raise AttributeError("Factory has no attribute %r" % (name,))

	def __repr__(self):
		state = self._state()
		return "Factory(%r): %d inserted, %.6g kg, %d failed, %d bursts%s" % (
		        self.label, state['inserted'], state['insertedMass'], state['failed'], state['bursts'], ', done' if state['done'] else ''
		)

	def burst(self):
		"""Insert the particles due since the last burst (see :func:`factory`); return the ids inserted."""
		state = self._state()
		if state['done']:
			return []
		d = _Distribution(
		        state['lower'], state['upper'], [tuple(s) for s in state['shapes']], state['model'], state['nSpheres'], state['material'],
		        state['maxAttempts']
		)
		rng = np.random.Generator(np.random.PCG64())
		rng.bit_generator.state = state['rng']
		now = O.time
		if state['lastTime'] is None:
			state['startTime'] = state['lastTime'] = now - state['iterPeriod'] * O.dt
		state['owed'] += (state['rate'] or state['massRate']) * (now - state['lastTime'])
		state['lastTime'] = now
		state['bursts'] += 1
		placer, ids = None, []
		velocity = Vector3(*state['velocity'])
		while not self._reached(state):
			if state['pending'] is None:
				k = int(rng.choice(len(d.shapes), p=d.weights))
				state['pending'] = [k, d.shapes[k].poses(rng, 1, d.upper - d.lower)[0]]
			k, pose = state['pending']
			shape = d.shapes[k]
			cost = 1.0 if state['rate'] else d.mass(shape)
			if state['owed'] < cost:
				break
			if placer is None:
				placer = _Placer(d, rng)
				placer.addScene()
			centre = placer.place(k, pose, d.maxAttempts)
			if centre is None:
				state['failed'] += 1
				break
			ids.append(placer.build(k, centre, pose[0], Vector3(*rng.random(3)), velocity))
			state['owed'] -= cost
			state['inserted'] += 1
			state['insertedMass'] += d.mass(shape)
			state['pending'] = None
		state['lastIds'] = ids
		if self._reached(state):
			state['done'] = True
			for engine in O.engines:
				if isinstance(engine, PyRunner) and engine.label == self.label:
					engine.dead = True
		state['rng'] = rng.bit_generator.state
		O.tags[TAG_PREFIX + self.label] = json.dumps(state)
		return ids

	@staticmethod
	def _reached(state):
		return (state['total'] is not None and
		        state['inserted'] >= state['total']) or (state['totalMass'] is not None and state['insertedMass'] >= state['totalMass'])
