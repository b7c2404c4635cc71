# -*- coding: utf-8
# PolySuperellipsoid in YADE against references written here (numpy, from the definition: eight octant pieces about
# the point where they meet, each Barr's super-ellipsoid with the half-lengths of its sides), for an egg (one axis
# asymmetric: no products of inertia), a tablet with one domed face and a grain with six different half-lengths (products
# of inertia: its body frame is rotated from its shape's frame):
# (a) mass properties: Monte Carlo over the pieces' box (400 000 points): the centre of mass at the body's origin and
#     the inertia tensor in the body frame diagonal and equal to the body's inertia, each within 5 standard errors of
#     the sample (the error of a mean of that many points; 4 sigma would flag 1 in 16 000 components by chance);
# (b) bounds: the Aabb of Bo1_Superellipsoid_Aabb (verletDist 0) contains every sampled surface point and touches the
#     sample's extremes within 1e-3 of the size on each of the six sides (the sampling grid's spacing is ~4e-3 of it);
# (c) contacts: 120 randomly posed pairs (poly-poly, poly-super-ellipsoid, poly-sphere), 1 m apart from each other:
#     after one step the pair has a real contact exactly when a sampled surface point of one lies inside the other (pairs
#     whose sampled gauge is within 3 % of the surface, the sampling's resolution, are not judged);
# (d) energy: 30 elastic (restitution 1) frictionless binary collisions of random poly pairs at criticalTimeStep(),
#     random orientations and offsets: kinetic energy after / before - 1 within 0.1 % (issue 27's bound for
#     super-ellipsoids, whose check measured 0.013 %);
# (e) symmetric half-lengths: a PolySuperellipsoid with equal sides has the Superellipsoid's volume and inertia to
#     1e-12 and a drop onto a wall and a facet with a collision follows the Superellipsoid's path to 1e-9 of its size
#     over 5 000 steps (the poly code paths differ by round-off only);
# (f) bad input: wrong counts, non-positive or NaN half-lengths, shape indices outside [2, 10] raise ValueError or
#     TypeError naming the problem, and an invalid attribute keeps the previous values;
# (g) text export and import give back the same bodies (shape, pose, mass, inertia);
# (h) the surface mesh (GUI, VTK) of each shape is closed, its vertices on the surface (the gauge here, 1e-12), wound
#     outwards, and it encloses the volume within 1 % (inscribed in the convex shape: 0 to -1 %; -0.4 to -0.6 % measured);
# (i) in a periodic cell, pairs that touch across a face have the depth of the same pair side by side in an open scene
#     (to 1e-12 of the size: the cell shifts one body by its period, which rounds);
# (j) O.save and O.load give back the same shapes (volume, bounding radius, octant origin, frame, support point);
# (k) pack.cloud of eggs, grains and super-ellipsoids: every sampled surface point inside the box, the mass the shape's,
#     and no sampled surface point of one particle inside another (the pairs whose enclosing spheres meet).
import math

O.reset()

from superellipsoid.devtools.testing import check, headOnCollision, uniformRotation

SHAPES = {
        'egg': ((0.010, 0.010, 0.010, 0.010, 0.012, 0.018), (2.0, 2.0)),
        'tablet': ((0.008, 0.008, 0.008, 0.008, 0.003, 0.0015), (2.0, 4.0)),
        'grain': ((0.012, 0.004, 0.010, 0.005, 0.009, 0.004), (3.0, 2.5)),
}


def _polyCheck():
	import os
	import random
	import tempfile
	import numpy as np
	from yade import utils
	from yade.wrapper import FrictMat, PolySuperellipsoid
	from yade.minieigenHP import Matrix3, Quaternion, Vector3
	from superellipsoid import criticalTimeStep, engines, polySuperellipsoid, superellipsoid
	from superellipsoid.export import textExport, textImport
	from superellipsoid.measures import kineticEnergy

	def sides(half):
		"""(half-lengths along +x, +y, +z; along -x, -y, -z) of a six-tuple (+x, -x, +y, -y, +z, -z)."""
		return np.array(half[0::2]), np.array(half[1::2])

	def gauge(y, half, indices):
		"""Barr's F + 1 of points y (n x 3) about the octant origin, each in the piece of its octant."""
		plus, minus = sides(half)
		s1, s2 = indices
		u = np.abs(y) / np.where(y >= 0, plus, minus)
		return (u[:, 0]**s2 + u[:, 1]**s2)**(s1 / s2) + u[:, 2]**s1

	def surface(half, indices, n=120):
		"""Surface points about the octant origin on a grid of Barr's angles (eta, omega), each octant's half-lengths."""
		plus, minus = sides(half)
		e1, e2 = 2 / indices[0], 2 / indices[1]
		eta, omega = np.meshgrid(np.linspace(-math.pi / 2, math.pi / 2, n), np.linspace(-math.pi, math.pi, 2 * n))
		eta, omega = eta.ravel(), omega.ravel()
		signed = lambda v, e: np.sign(v) * np.abs(v)**e
		ring = signed(np.cos(eta), e1)
		unit = np.column_stack([ring * signed(np.cos(omega), e2), ring * signed(np.sin(omega), e2), signed(np.sin(eta), e1)])
		return unit * np.where(unit >= 0, plus, minus)

	def frameOf(shape):
		"""(the shape's frame in the body's, where the pieces meet in the body frame) of any particle shape."""
		if isinstance(shape, PolySuperellipsoid):
			return shape.shapeFrame(), shape.octantOrigin()
		return Quaternion.Identity, Vector3.Zero

	def toBody(shape, y):
		"""Points about the octant origin -> the body frame (its origin the centre of mass)."""
		frame, origin = frameOf(shape)
		return y @ np.array(frame.toRotationMatrix()).T + np.array(origin)

	def fromBody(shape, x):
		"""Body-frame points -> about the octant origin, in the shape's frame."""
		frame, origin = frameOf(shape)
		return (x - np.array(origin)) @ np.array(frame.toRotationMatrix())

	def toPieces(body, x):
		"""Global points -> about the body's octant origin, in its shape's frame."""
		return fromBody(body.shape, (x - np.array(body.state.pos)) @ np.array(body.state.ori.toRotationMatrix()))

	def globalSurface(body, half, indices, n=60):
		local = toBody(body.shape, surface(half, indices, n))
		return local @ np.array(body.state.ori.toRotationMatrix()).T + np.array(body.state.pos)

	def newScene(restitution=0.5):
		O.reset()
		O.materials.append(FrictMat(young=1e7, poisson=0.3, density=2500.0, frictionAngle=0.0))
		O.engines = engines(gravity=(0, 0, 0), restitution=restitution)

	# (a) mass properties
	rng = np.random.default_rng(31)
	for name, (half, indices) in SHAPES.items():
		newScene()
		body = polySuperellipsoid((0, 0, 0), half, indices)
		plus, minus = sides(half)
		y = rng.uniform(-minus, plus, size=(400000, 3))
		inside = gauge(y, half, indices) < 1
		x = toBody(body.shape, y[inside])
		boxVolume = np.prod(plus + minus)
		fraction = inside.mean()
		volume = fraction * boxVolume
		volumeError = boxVolume * math.sqrt(fraction * (1 - fraction) / len(y))
		check(
		        abs(body.shape.volume() - volume) < 5 * volumeError,
		        "%s: volume %g, Monte Carlo %g +- %g" % (name, body.shape.volume(), volume, volumeError)
		)
		centre, centreError = x.mean(axis=0), x.std(axis=0) / math.sqrt(len(x))
		check(np.all(np.abs(centre) < 5 * centreError), "%s: the centre of mass is at %s in the body frame (+- %s)" % (name, centre, centreError))
		# per point: rho V (|x|^2 I - x x^T), whose mean is the inertia tensor (V taken as exact: its error is checked above)
		samples = 2500.0 * body.shape.volume() * (np.einsum('ni,ni->n', x, x)[:, None, None] * np.eye(3) - np.einsum('ni,nj->nij', x, x))
		tensor, tensorError = samples.mean(axis=0), samples.std(axis=0) / math.sqrt(len(x))
		expected = np.diag(list(body.state.inertia))
		check(
		        np.all(np.abs(tensor - expected) < 5 * tensorError),
		        "%s: inertia tensor in the body frame\n%s\nMonte Carlo\n%s\n+- %s" % (name, expected, tensor, tensorError)
		)
		framed = not np.allclose(np.array(body.shape.shapeFrame().toRotationMatrix()), np.eye(3))
		check(framed == (name == 'grain'), "%s: shapeFrame %s (a rotated frame expected only for the grain)" % (name, body.shape.shapeFrame()))
	print("checkPolySuperellipsoid: (a) volume, centre of mass and inertia of %s within 5 standard errors of Monte Carlo" % ', '.join(SHAPES))

	# (b) bounds
	newScene()
	O.engines = [ForceResetter(), InsertionSortCollider([Bo1_Superellipsoid_Aabb()], verletDist=0), NewtonIntegrator(gravity=(0, 0, 0))]
	posed = []
	for k, (name, (half, indices)) in enumerate(sorted(SHAPES.items()) * 3):
		body = polySuperellipsoid((0.1 * k, 0, 0), half, indices, orientation=uniformRotation(random.Random(k)))
		posed.append((O.bodies.append(body), half, indices))
	O.dt = 1e-6
	O.step()
	for i, half, indices in posed:
		body = O.bodies[i]
		points = globalSurface(body, half, indices, 120)
		low, high, size = np.array(body.bound.min), np.array(body.bound.max), max(half)
		check(np.all(points >= low - 1e-12) and np.all(points <= high + 1e-12), "body %d: surface points outside its Aabb" % i)
		slack = np.concatenate([points.min(axis=0) - low, high - points.max(axis=0)])
		check(np.all(slack < 1e-3 * size), "body %d: the Aabb is %s larger than the surface sample (size %g)" % (i, slack, size))
	print("checkPolySuperellipsoid: (b) %d Aabbs contain and touch their sampled surfaces" % len(posed))

	# (c) contacts against sampled overlap
	newScene()
	rng = random.Random(7)
	pairs = []
	for k in range(120):
		first = SHAPES[rng.choice(sorted(SHAPES))]
		kind = k % 3
		a = polySuperellipsoid((k, 0, 0), first[0], first[1], orientation=uniformRotation(rng))
		if kind == 0:
			second = SHAPES[rng.choice(sorted(SHAPES))]
			b = polySuperellipsoid((k, 0, 0), second[0], second[1], orientation=uniformRotation(rng))
		elif kind == 1:
			second = ((0.009, 0.009, 0.006, 0.006, 0.004, 0.004), (2.5, 3.5))  # an ordinary super-ellipsoid's six sides
			b = superellipsoid((k, 0, 0), (0.009, 0.006, 0.004), (2.5, 3.5), orientation=uniformRotation(rng))
		else:
			second = ((0.005,) * 6, (2.0, 2.0))
			b = utils.sphere((k, 0, 0), 0.005)
		direction = Vector3(*(rng.gauss(0, 1) for _ in range(3))).normalized()
		b.state.pos = Vector3(k, 0, 0) + direction * rng.uniform(0.004, 0.022)
		pairs.append((O.bodies.append(a), O.bodies.append(b), first, second, kind))
	O.dt = 1e-9
	O.step()
	judged = 0
	for i, j, first, second, kind in pairs:
		a, b = O.bodies[i], O.bodies[j]
		deepest = min(gauge(toPieces(b, globalSurface(a, *first)), *second).min(), gauge(toPieces(a, globalSurface(b, *second)), *first).min())
		if abs(deepest - 1) < 0.03:
			continue
		judged += 1
		touching = O.interactions.has(i, j) and O.interactions[i, j].isReal
		check(touching == (deepest < 1), "pair %d-%d (kind %d): contact %s, sampled gauge %g" % (i, j, kind, touching, deepest))
	check(judged > 80, "only %d of 120 pairs judged" % judged)
	print("checkPolySuperellipsoid: (c) %d pairs: contacts where the sampled surfaces overlap, and only there" % judged)

	# (d) elastic collisions
	worst = 0.0
	for case in range(30):
		rng = random.Random(100 + case)
		newScene(restitution=1.0)
		made = []
		for _ in range(2):
			half = [0.004 * rng.uniform(0.5, 2.0) for _ in range(6)]
			made.append(polySuperellipsoid((0, 0, 0), half, (rng.uniform(2, 10), rng.uniform(2, 10)), orientation=uniformRotation(rng)))
		small = min(body.shape.smallestHalfLength() for body in made)
		sideways = Vector3(0, rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6)) * small
		_, change = headOnCollision(made[0], made[1], sideways, 0.05 * small)
		check(change is not None, "collision %d: the bodies never touched" % case)
		check(abs(change) < 1e-3, "collision %d: kinetic energy changed by %.3g %%" % (case, 100 * change))
		worst = max(worst, abs(change))
	print("checkPolySuperellipsoid: (d) 30 elastic collisions of random pairs: energy within %.2g %%" % (100 * worst))

	# (e) symmetric sides: the Superellipsoid's results
	def drop(poly):
		"""Two bodies thrown at a wall and a slanted facet, and at each other; returns their poses, the bodies and the
		kinds of contact they made (wall, facet, pair)."""
		newScene()
		O.engines = engines(restitution=0.5)
		O.materials[0].frictionAngle = math.atan(0.5)
		wall = O.bodies.append(utils.wall(0, axis=2))
		facet = O.bodies.append(utils.facet([(0.0, -0.03, 0.004), (0.07, -0.03, 0.010), (0.035, 0.04, 0.007)]))
		ids = []
		for k, (half, indices) in enumerate((((0.006, 0.004, 0.003), (2.0, 2.0)), ((0.005, 0.005, 0.002), (3.0, 6.0)))):
			orientation = uniformRotation(random.Random(k))
			centre = ((0.0, 0.0, 0.008), (0.035, 0.0, 0.016))[k]
			if poly:
				six = [h for h in half for _ in range(2)]
				ids.append(O.bodies.append(polySuperellipsoid(centre, six, indices, orientation=orientation)))
			else:
				ids.append(O.bodies.append(superellipsoid(centre, half, indices, orientation=orientation)))
		O.bodies[ids[0]].state.vel = Vector3(0.1, 0, -0.5)
		O.bodies[ids[1]].state.vel = Vector3(-1.5, 0, -0.8)
		O.dt = criticalTimeStep(impactVelocity=1.0)
		kinds = set()
		for step in range(5000):
			O.step()
			for I in O.interactions:
				if I.isReal:
					kinds.add({wall: 'wall', facet: 'facet'}.get(min(I.id1, I.id2), 'pair'))
		return [(np.array(O.bodies[i].state.pos), np.array(list(O.bodies[i].state.ori))) for i in ids], [O.bodies[i] for i in ids], kinds

	ordinary, ordinaryBodies, kinds = drop(False)
	check(kinds == {'wall', 'facet', 'pair'}, "the drop made only %s contacts" % sorted(kinds))
	symmetric, symmetricBodies, _ = drop(True)
	for (p0, q0), (p1, q1), b0, b1 in zip(ordinary, symmetric, ordinaryBodies, symmetricBodies):
		check(abs(b1.shape.volume() / b0.shape.volume() - 1) < 1e-12, "symmetric sides: volume %r, not %r" % (b1.shape.volume(), b0.shape.volume()))
		check(np.allclose(np.array(b1.state.inertia), np.array(b0.state.inertia), rtol=1e-12, atol=0), "symmetric sides: inertia differs")
		departure = np.abs(p1 - p0).max()
		check(departure < 1e-9 * 0.006, "symmetric sides: the path departs by %g m from the Superellipsoid's" % departure)
		check(min(np.abs(q1 - q0).max(), np.abs(q1 + q0).max()) < 1e-7, "symmetric sides: orientation %s, not %s" % (q1, q0))
	print("checkPolySuperellipsoid: (e) equal sides follow the Superellipsoid's path to round-off over 5 000 steps (wall, facet and pair contacts)")

	# (f) bad input
	refused = [
	        ((0.01,) * 5, ValueError, 'must have 6 components'),
	        ((0.01,) * 5 + (-0.01,), ValueError, 'along -z'),
	        ((0.01, float('nan')) + (0.01,) * 4, ValueError, 'must be finite'),
	        ('abcdef', TypeError, 'sequence of 6 numbers'),
	]
	for half, error, words in refused:
		try:
			polySuperellipsoid((0, 0, 0), half)
		except error as e:
			check(words in str(e), "halfLengths=%r: %s does not say %r" % (half, e, words))
		else:
			check(False, "halfLengths=%r was accepted" % (half,))
	for indices in ((1.5, 2.0), (2.0, 11.0)):
		try:
			polySuperellipsoid((0, 0, 0), (0.01,) * 6, indices)
		except ValueError as e:
			check('shape index' in str(e), "shapeIndices=%r: %s" % (indices, e))
		else:
			check(False, "shapeIndices=%r was accepted" % (indices,))
	body = polySuperellipsoid((0, 0, 0), SHAPES['egg'][0])
	try:
		body.shape.negativeHalfLengths = Vector3(0.01, -1, 0.01)
	except ValueError as e:
		check('previous values kept' in str(e), "%s" % e)
	else:
		check(False, "a negative half-length was accepted")
	check(tuple(body.shape.negativeHalfLengths) == (0.010, 0.010, 0.018), "the previous values were not kept: %s" % body.shape.negativeHalfLengths)
	print("checkPolySuperellipsoid: (f) bad input refused with clear errors")

	# (g) text export and import
	newScene()
	written = [
	        O.bodies.append(polySuperellipsoid((0.03 * k, 0, 0), half, indices, orientation=uniformRotation(random.Random(k))))
	        for k, (half, indices) in enumerate(SHAPES.values())
	]
	path = os.path.join(tempfile.mkdtemp(prefix='checkPolySuperellipsoid'), 'bed.txt')
	textExport(path, written)
	read = textImport(path)
	for i, j in zip(written, read):
		a, b = O.bodies[i], O.bodies[j]
		check(type(b.shape).__name__ == 'PolySuperellipsoid', "imported a %s" % type(b.shape).__name__)
		check(a.shape.halfLengths == b.shape.halfLengths and a.shape.negativeHalfLengths == b.shape.negativeHalfLengths, "imported half-lengths differ")
		check(a.state.pos == b.state.pos and a.state.ori == b.state.ori, "imported pose differs")
		check(
		        abs(a.state.mass / b.state.mass - 1) < 1e-15 and (a.state.inertia - b.state.inertia).norm() <= 1e-15 * a.state.inertia.norm(),
		        "imported mass or inertia differs"
		)
	print("checkPolySuperellipsoid: (g) text export and import give back %d poly-super-ellipsoids" % len(read))

	# (h) surface meshes (the GUI's and ParaView's)
	for name, (half, indices) in SHAPES.items():
		shape = polySuperellipsoid((0, 0, 0), half, indices).shape
		vertices, triangles = shape.surfaceMesh(12)
		v, t = np.array([list(x) for x in vertices]), np.array(triangles)
		edges = {}
		for a, b, c in t:
			for edge in ((a, b), (b, c), (c, a)):
				edges[tuple(sorted(edge))] = edges.get(tuple(sorted(edge)), 0) + 1
		check(set(edges.values()) == {2}, "%s: the mesh is not closed (edges shared by %s triangles)" % (name, sorted(set(edges.values()))))
		onSurface = gauge(fromBody(shape, v), half, indices)
		check(np.abs(onSurface - 1).max() < 1e-12, "%s: mesh vertices off the surface by %g in the gauge" % (name, np.abs(onSurface - 1).max()))
		enclosed = np.einsum('ij,ij->i', v[t[:, 0]], np.cross(v[t[:, 1]], v[t[:, 2]])).sum() / 6
		check(
		        -0.01 < enclosed / shape.volume() - 1 <= 0,
		        "%s: the mesh encloses %g of the volume (inscribed: within 1 %%)" % (name, enclosed / shape.volume())
		)
	print("checkPolySuperellipsoid: (h) surface meshes closed, on the surface, wound outwards, within 1 % of the volume")

	# (i) a periodic cell: contacts across its faces are those of the pair placed side by side in an open scene
	def acrossFaces(periodic):
		newScene()
		size = 0.08
		if periodic:
			O.periodic = True
			O.cell.hSize = Matrix3(size, 0, 0, 0, size, 0, 0, 0, size)
		ids, rng = [], random.Random(11)
		for k in range(6):
			half, indices = SHAPES[sorted(SHAPES)[k % 3]]
			near = Vector3(0.004 + 0.001 * k, 0.005 + 0.007 * k, 0.025)
			a = polySuperellipsoid(near, half, indices, orientation=uniformRotation(rng))
			b = polySuperellipsoid(near + Vector3(size - 0.013, 0.003, 0), half, indices, orientation=uniformRotation(rng))
			if not periodic:
				b.state.pos -= Vector3(size, 0, 0)  # its image on the other side of the face x = 0
			ids.append((O.bodies.append(a), O.bodies.append(b)))
		O.dt = 1e-9
		O.step()
		return [O.interactions[i, j].geom.penetrationDepth if O.interactions.has(i, j) and O.interactions[i, j].isReal else None for i, j in ids]

	inCell, open_ = acrossFaces(True), acrossFaces(False)
	check(sum(d is not None for d in open_) >= 4, "only %d of the 6 open pairs touch" % sum(d is not None for d in open_))
	for d0, d1 in zip(inCell, open_):
		check((d0 is None) == (d1 is None) and (d0 is None or abs(d0 - d1) <= 1e-12 * 0.01), "periodic depth %r, open %r" % (d0, d1))
	print("checkPolySuperellipsoid: (i) a periodic cell's contacts across its faces are the open scene's (%d pairs)" % sum(d is not None for d in open_))

	# (j) saved and loaded: the same shapes (the attributes are read before the shape is rebuilt)
	newScene()
	saved = [
	        O.bodies.append(polySuperellipsoid((0.04 * k, 0, 0), half, indices, orientation=uniformRotation(random.Random(k))))
	        for k, (half, indices) in enumerate(SHAPES.values())
	]
	before = [
	        (
	                O.bodies[i].shape.volume(), O.bodies[i].shape.boundingRadius(), O.bodies[i].shape.octantOrigin(), O.bodies[i].shape.shapeFrame(),
	                O.bodies[i].shape.supportPoint(Vector3(1, 2, 3))
	        ) for i in saved
	]
	path = os.path.join(tempfile.mkdtemp(prefix='checkPolySuperellipsoid'), 'scene.yade.gz')
	O.save(path)
	O.reset()
	O.load(path)
	after = [
	        (
	                O.bodies[i].shape.volume(), O.bodies[i].shape.boundingRadius(), O.bodies[i].shape.octantOrigin(), O.bodies[i].shape.shapeFrame(),
	                O.bodies[i].shape.supportPoint(Vector3(1, 2, 3))
	        ) for i in saved
	]
	check(before == after, "a loaded scene's shapes differ:\n%s\n%s" % (before, after))
	print("checkPolySuperellipsoid: (j) O.save and O.load keep the shapes")

	# (k) pack.cloud places them: inside the box, apart, with their mass
	from superellipsoid import pack
	from superellipsoid.bodies import sixHalfLengths
	newScene()
	lower, upper = np.zeros(3), np.array([0.12, 0.12, 0.12])
	mixture = [(2, SHAPES['egg'][0], SHAPES['egg'][1]), (1, SHAPES['grain'][0], SHAPES['grain'][1]), (1, (0.008, 0.006, 0.005), (3.0, 3.0))]
	ids = pack.cloud(tuple(lower), tuple(upper), 60, mixture, seed=3)
	bodies = [O.bodies[i] for i in ids]
	polyBodies = [b for b in bodies if isinstance(b.shape, PolySuperellipsoid)]
	check(len(polyBodies) > 30, "only %d of 60 bodies are poly-super-ellipsoids" % len(polyBodies))

	def surfaceOf(body):
		six = sixHalfLengths(body.shape)
		return globalSurface(body, six, tuple(body.shape.shapeIndices), 30), (six, tuple(body.shape.shapeIndices))

	surfaces = [surfaceOf(b) for b in bodies]
	for body, (points, _) in zip(bodies, surfaces):
		check(np.all(points >= lower - 1e-12) and np.all(points <= upper + 1e-12), "body %d reaches out of the box" % body.id)
		check(abs(body.state.mass / (body.shape.volume() * O.materials[0].density) - 1) < 1e-12, "body %d: mass %r" % (body.id, body.state.mass))
	close = 0
	for m in range(len(bodies)):
		for n in range(m + 1, len(bodies)):
			a, b = bodies[m], bodies[n]
			if (a.state.pos - b.state.pos).norm() > a.shape.boundingRadius() + b.shape.boundingRadius():
				continue
			close += 1
			deepest = min(gauge(toPieces(b, surfaces[m][0]), *surfaces[n][1]).min(), gauge(toPieces(a, surfaces[n][0]), *surfaces[m][1]).min())
			check(deepest > 1, "bodies %d and %d overlap (a sampled surface point at gauge %g in the other)" % (a.id, b.id, deepest))
	print(
	        "checkPolySuperellipsoid: (k) pack.cloud placed %d poly-super-ellipsoids among 60 particles: inside the box, %d close pairs apart" %
	        (len(polyBodies), close)
	)


_polyCheck()
