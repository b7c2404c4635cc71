# -*- coding: utf-8
# Check that the collider's stride never misses a contact: SuperellipsoidCollider reruns only when a body has moved
# by more than its verlet distance or a super-ellipsoid has turned by more than rotationMargin, and its bounds carry
# those margins. 64 elongated super-ellipsoids (aspect 3, indices 2 to 4), packed side by side 2-4 mm apart, start to
# tumble (|w| = 50 rad/s) in a box of walls without gravity, with engines()' defaults (verlet distance 0.03 of the smallest half-length, rotation
# margin 0.02 rad). Before each of its steps their poses are copied into a second scene whose collider runs every step
# with exact boxes (verletDist = 0), which finds the contacts at those poses: each of its contacts deeper than 1e-6 of
# the smallest half-length must be a real interaction of the strided scene, with the same depth to within the Newton
# tolerance (both solve to 1e-6 of the size, from different warm starts). The strided collider must really skip steps
# and rerun after rotations. Negative control: YADE's own InsertionSortCollider with the same verlet distance (it
# watches translations only) misses contacts in the same run. The same in a box of facets (geom.facetBox), whose
# functors set aside the potential pairs they prove apart for the rest of the stride (the collider's next run wakes
# them): no contact missed there either, also when the box's lid, at rest so far, starts moving into the particles. Also: the verlet distance engines() resolves for a scene of spheres (0.1 of
# the radius) and for an explicit value (applied to super-ellipsoids as given).
O.reset()

from superellipsoid.devtools.testing import check


def _strideCheck():
	import random
	from yade import geom, utils
	from superellipsoid import superellipsoid, engines, criticalTimeStep

	smallest = 0.01

	def material():
		return O.materials.append(FrictMat(young=1e7, poisson=0.3, density=2500, frictionAngle=0.5))

	def build(engineList, container):
		rng = random.Random(3)
		mat = material()
		if container == 'facets':
			O.bodies.append(geom.facetBox((0, 0, 0), (0.14, 0.06, 0.06), material=mat))
		else:
			for axis, pos, sense in ((0, -0.14, 1), (0, 0.14, -1), (1, -0.06, 1), (1, 0.06, -1), (2, -0.06, 1), (2, 0.06, -1)):
				O.bodies.append(utils.wall(pos, axis=axis, sense=sense, material=mat))
		ids = []
		for i in range(4):
			for j in range(4):
				for k in range(4):
					shape = ((0.03, smallest, smallest), (rng.choice((2, 3, 4)), rng.choice((2, 3, 4))))
					b = O.bodies.append(
					        superellipsoid((-0.0975 + 0.065 * i, -0.036 + 0.024 * j, -0.036 + 0.024 * k), shape[0], shape[1], material=mat)
					)
					O.bodies[b].state.vel = Vector3(rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05))
					spin = Vector3(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1)).normalized() * 50
					inertia = O.bodies[b].state.inertia  # unrotated: the angular momentum is diag(inertia) w
					O.bodies[b].state.angMom = Vector3(inertia[0] * spin[0], inertia[1] * spin[1], inertia[2] * spin[2])
					ids.append(b)
		O.engines = engineList
		O.dt = 0.25 * criticalTimeStep(0.2)
		return ids

	def contacts():
		return {(min(I.id1, I.id2), max(I.id1, I.id2)): I.geom.penetrationDepth for I in O.interactions if I.isReal}

	def run(collider, container='walls', lidSpeed=0):
		"""Returns (missed contacts, contacts compared, max depth difference / smallest, collider runs, steps, verletDist,
		contacts compared with the lid). With lidSpeed, the facets of the box's top face start moving down at that speed
		[m/s] at a third of the run (set between two steps, as a user's PyRunner would)."""
		O.switchToScene(0)
		O.resetThisScene()
		engineList = engines(gravity=(0, 0, 0), restitution=0.9)
		if collider is not None:
			engineList[1] = collider
		ids = build(engineList, container)
		exactScene = O.addScene()
		O.switchToScene(exactScene)
		build(engines(gravity=(0, 0, 0), restitution=0.9, verletDist=0)[:4], container)  # contacts only: no integrator
		missed, compared, worst, steps, lidCompared = 0, 0, 0.0, 3000, 0
		O.switchToScene(0)
		lid = {b.id for b in O.bodies if isinstance(b.shape, Facet) and b.state.pos[2] > 0.05}
		for step in range(steps):
			O.switchToScene(0)
			if lidSpeed and step == steps // 3:
				for i in lid:
					O.bodies[i].state.vel = Vector3(0, 0, -lidSpeed)
			poses = [(b.state.pos, b.state.ori) for b in O.bodies]  # particles and moving facets alike
			O.step()
			strided = contacts()
			O.switchToScene(exactScene)
			for b, (pos, ori) in zip(O.bodies, poses):
				b.state.pos, b.state.ori = pos, ori
			O.step()
			for pair, depth in contacts().items():
				if depth <= 1e-6 * smallest:
					continue
				compared += 1
				lidCompared += pair[0] in lid or pair[1] in lid
				if pair not in strided:
					missed += 1
				else:
					worst = max(worst, abs(strided[pair] - depth) / smallest)
		O.switchToScene(0)
		setAside = sum(f.pairsSetAside() for f in O.engines[2].geomDispatcher.functors if hasattr(f, 'pairsSetAside'))
		return missed, compared, worst, O.engines[1].numAction, steps, O.engines[1].verletDist, lidCompared, setAside

	missed, compared, worst, runs, steps, verlet, _, _ = run(None)
	check(compared > 200, "too few contacts to compare (%d): the bodies do not collide" % compared)
	check(missed == 0, "the strided collider missed %d of %d contacts" % (missed, compared))
	check(worst < 1e-5, "depth differs by %.3g of the smallest half-length from the every-step collider's" % worst)
	check(abs(verlet - 0.03 * smallest) < 1e-15, "engines()' verlet distance for super-ellipsoids is %g, not 0.03 x %g" % (verlet, smallest))
	check(O.engines[1].rotationMargin == 0.02, "rotation margin %g, expected the default 0.02" % O.engines[1].rotationMargin)
	check(10 < runs < steps / 2, "the strided collider ran %d times in %d steps: no stride, or no rerun after rotations" % (runs, steps))
	print(
	        "checkColliderStride: %d steps, %d contacts compared with an every-step collider: %d missed, depth within %.2g of the "
	        "smallest half-length; collider ran %d times (verletDist %.3g m, rotationMargin 0.02)" % (steps, compared, missed, worst, runs, verlet)
	)

	missed, compared, worst, runs, steps, _, _, setAside = run(None, 'facets')
	check(setAside > 1000, "the facet functors set aside %d pairs: the path under test was not taken" % setAside)
	check(compared > 200, "too few contacts to compare in the box of facets (%d)" % compared)
	check(missed == 0, "in a box of facets the strided collider missed %d of %d contacts" % (missed, compared))
	check(worst < 1e-5, "in a box of facets depth differs by %.3g of the smallest half-length" % worst)
	check(10 < runs < steps / 2, "in a box of facets the strided collider ran %d times in %d steps" % (runs, steps))
	print(
	        "checkColliderStride: in a box of facets, %d contacts compared: %d missed, depth within %.2g of the smallest half-length; "
	        "collider ran %d times, %d potential pairs set aside for the rest of a stride" % (compared, missed, worst, runs, setAside)
	)

	# The lid starts moving down after a third of the run: its pairs set aside while it rested must be looked at again
	# (the collider reruns when a resting facet moves), or the lid would pass into the particles unseen.
	lidSpeed = 0.025 / (2000 * O.dt)  # reaches the particles' layer within the run
	missed, compared, worst, runs, steps, _, lidCompared, _ = run(None, 'facets', lidSpeed)
	check(lidCompared > 50, "the moving lid touched too few particles (%d contacts compared)" % lidCompared)
	check(missed == 0, "with a lid that starts moving the strided collider missed %d of %d contacts" % (missed, compared))
	check(worst < 1e-5, "with a moving lid depth differs by %.3g of the smallest half-length" % worst)
	print(
	        "checkColliderStride: a lid of facets that starts moving at %.2g m/s: %d contacts compared (%d with the lid): %d missed, "
	        "depth within %.2g of the smallest half-length" % (lidSpeed, compared, lidCompared, missed, worst)
	)

	plainMissed, plainCompared, _, plainRuns, _, _, _, _ = run(
	        InsertionSortCollider([Bo1_Superellipsoid_Aabb(), Bo1_Wall_Aabb()], verletDist=verlet, label='collider')
	)
	print(
	        "checkColliderStride: negative control, YADE's InsertionSortCollider with the same verlet distance: %d of %d contacts missed (%d runs)" %
	        (plainMissed, plainCompared, plainRuns)
	)
	check(plainMissed > 0, "the negative control (YADE's collider, blind to rotations) missed no contact: the check cannot fail")

	O.switchToScene(0)
	O.resetThisScene()
	mat = material()
	O.bodies.append([utils.sphere((0.05 * i, 0, 0), 0.004, material=mat) for i in range(3)])
	O.engines = engines(gravity=(0, 0, 0))
	O.dt = 1e-6
	O.step()
	check(abs(O.engines[1].verletDist - 0.1 * 0.004) < 1e-15, "engines()' verlet distance for spheres is %g, not 0.1 x radius" % O.engines[1].verletDist)
	O.resetThisScene()
	mat = material()
	O.bodies.append(superellipsoid((0, 0, 0), (0.02, 0.01, 0.005), (2, 2), material=mat))
	O.engines = engines(gravity=(0, 0, 0), verletDist=-0.2)
	O.dt = 1e-6
	O.step()
	check(abs(O.engines[1].verletDist - 0.2 * 0.005) < 1e-15, "an explicit verletDist=-0.2 gave %g, not 0.2 x 0.005" % O.engines[1].verletDist)
	print("checkColliderStride: engines() verlet distance 0.1 x radius for spheres, an explicit -0.2 kept for super-ellipsoids")


_strideCheck()
