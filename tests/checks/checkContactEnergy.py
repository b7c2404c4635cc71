# -*- coding: utf-8
# Check that contacts keep energy honest (conservation laws as the reference), for super-ellipsoids of any shape:
# (a) binary elastic frictionless collisions (restitution 1) of 100 random pairs: half-lengths with aspect up to 5,
#     s1, s2 in [2, 10], random orientations and sideways offsets, 1 m/s each, no gravity, at criticalTimeStep():
#     kinetic energy after / before - 1 within 0.1 % for every pair, and converged in the time step (the largest error
#     at dt/4 at most half that at dt: the error is first order in dt, 0.25-0.35 of it measured);
# (b) elastic frictionless gases of 150 particles in a periodic cell (no walls, no gravity; solid fraction 0.1):
#     spheres, ellipsoids of aspect 0.5-3, rounded cubes (s1, s2 from 2, 3, 4, 6) and their mix, 3 seeds each, run for
#     25 collisions per particle: the energy (kinetic + elastic, from O.energy) changes by at most 0.2 % or 3x the sphere
#     gas's change in the same seed, whichever is larger; linear momentum conserved to round-off (1e-12 of sum m |v|);
#     the rotational share of the kinetic energy near equipartition (0.3-0.6: 0.34-0.49 measured over the
#     aspherical gases after 25 collisions, 1/2 at equilibrium); the mixed gas of seed 1 again at dt/4 changes its
#     energy less (the error converges); O.energy books no dissipation (below 1e-7 of the initial energy: the round-off
#     of the dashpots' forces, measured 1e-9), and its kinetic
#     energy equals the bodies' (YADE's NewtonIntegrator weighs an aspherical body's spin wrongly, see
#     SuperellipsoidIntegrator);
# (c) the mixed gas with friction 0.5 and rolling resistance 0.1 (restitution 1): its mechanical energy never grows
#     (every sample within 2e-4 of the lowest energy before it: the integration noise of the elastic gases) and
#     O.energy.total() stays within 1e-3 of the initial energy: what is lost is booked as friction and rolling
#     dissipation.
# Measured: binary collisions within 0.013 % (0.0007 % at dt/4); gases within 0.07 % (docs/physics.md, what the law conserves). Before this law
# the binary collisions were off by up to +23 % / -14 %, the mixed gas by +25 %.
import math

O.reset()

from superellipsoid.devtools.testing import check, gasParticleShape, headOnCollision, slowCheck, uniformRotation


def _seEnergyCheck():
	import random
	from yade.wrapper import FrictMat
	from yade.minieigenHP import Matrix3, Quaternion, Vector3
	from superellipsoid import criticalTimeStep, engines, superellipsoid
	from superellipsoid.measures import kineticEnergy

	E, nu, rho = 1e7, 0.3, 2500.0

	def newScene(friction=0.0, rollingFriction=0.0):
		O.reset()
		O.materials.append(FrictMat(young=E, poisson=nu, density=rho, frictionAngle=math.atan(friction)))
		O.engines = engines(gravity=(0, 0, 0), restitution=1.0, rollingFriction=rollingFriction)

	def collision(rng, dtFactor):
		"""Kinetic energy after / before - 1 of one random elastic collision."""
		newScene()
		shapes = []
		for k in range(2):
			aspect = math.exp(rng.uniform(-math.log(5), math.log(5)))
			size = 0.004 * rng.uniform(0.7, 1.4)
			half = (size * max(aspect, 1), size * rng.uniform(0.6, 1), size / min(aspect, 1))
			shapes.append((half, (rng.uniform(2, 10), rng.uniform(2, 10)), uniformRotation(rng)))
		a = superellipsoid((0, 0, 0), shapes[0][0], shapes[0][1], orientation=shapes[0][2])
		b = superellipsoid((0, 0, 0), shapes[1][0], shapes[1][1], orientation=shapes[1][2])
		small = min(min(shapes[0][0]), min(shapes[1][0]))
		offset = Vector3(0, rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6)) * small
		# body b starts where the support extents along x leave a gap of 5 % of the smaller half-length
		_, change = headOnCollision(a, b, offset, 0.05 * small, dtFactor)
		check(change is not None, "collision %s: the bodies never touched" % (shapes,))
		return change

	# (a)
	worst, worstFine = 0.0, 0.0
	for case in range(100):
		rng = random.Random(case)
		error = collision(rng, 1.0)
		check(abs(error) <= 1e-3, "binary collision %d: kinetic energy changed by %.4f %% (at most 0.1 %%)" % (case, 100 * error))
		if abs(error) > worst:
			worst, worstCase = abs(error), case
	worstFine = abs(collision(random.Random(worstCase), 0.25))
	print("binary collisions: largest |dE/E| %.4f %% (pair %d), %.4f %% at dt/4" % (100 * worst, worstCase, 100 * worstFine))
	check(worstFine <= 0.5 * worst, "binary collision %d does not converge: %.4f %% at dt, %.4f %% at dt/4" % (worstCase, 100 * worst, 100 * worstFine))

	# (b), (c)
	def gas(kind, seed, dtFactor=1.0, friction=0.0, rollingFriction=0.0, collisions=25, n=150, fraction=0.1, total0=None):
		"""Run a gas; return (energy change / initial, momentum change / sum m|v|, rotational share, O.energy's
		dissipation / initial, largest growth of the mechanical energy over its running minimum / initial); `total0`, a
		list, receives O.energy.total() at the start."""
		rng = random.Random(seed)
		newScene(friction, rollingFriction)
		O.periodic = True
		shapes = [gasParticleShape(kind, rng) for i in range(n)]
		side = (sum(4 / 3.0 * math.pi * h[0] * h[1] * h[2] for h, s in shapes) / fraction)**(1 / 3.0)
		O.cell.hSize = Matrix3(side, 0, 0, 0, side, 0, 0, 0, side)
		m = int(math.ceil(n**(1 / 3.0)))
		ids = []
		for i, (half, indices) in enumerate(shapes):
			centre = ((i % m + 0.5) * side / m, ((i // m) % m + 0.5) * side / m, (i // (m * m) + 0.5) * side / m)
			body = superellipsoid(centre, half, indices, orientation=uniformRotation(rng))
			body.state.vel = Vector3(rng.gauss(0, 1), rng.gauss(0, 1), rng.gauss(0, 1))
			ids.append(O.bodies.append(body))
		O.dt = dtFactor * criticalTimeStep(impactVelocity=2 * max(O.bodies[i].state.vel.norm() for i in ids))
		O.trackEnergy = True
		momentum0 = sum((O.bodies[i].state.mass * O.bodies[i].state.vel for i in ids), Vector3.Zero)
		scale = sum(O.bodies[i].state.mass * O.bodies[i].state.vel.norm() for i in ids)
		O.step()

		def mechanical():
			terms = dict(O.energy.items())  # elastPotential appears with the first contact
			return terms['kinetic'] + terms.get('elastPotential', 0.0)

		energy0 = mechanical()
		if total0 is not None:
			total0.append(O.energy.total())
		lowest, growth, seen, last = energy0, 0.0, 0, set()
		while seen < collisions * n / 2:
			O.run(49, True)
			before = kineticEnergy(ids)  # what the integrator counts in the next step, from these velocities
			O.step()
			check(
			        abs(O.energy['kinetic'] - before) <= 1e-12 * before,
			        "%s gas: O.energy's kinetic energy %.15g J, the bodies' %.15g J" % (kind, O.energy['kinetic'], before)
			)
			now = set((I.id1, I.id2) for I in O.interactions if I.isReal)
			seen, last = seen + len(now - last), now
			lowest = min(lowest, mechanical())
			growth = max(growth, mechanical() - lowest)
		momentum = sum((O.bodies[i].state.mass * O.bodies[i].state.vel for i in ids), Vector3.Zero)
		translational = sum(0.5 * O.bodies[i].state.mass * O.bodies[i].state.vel.squaredNorm() for i in ids)
		kinetic = kineticEnergy(ids)
		dissipated = sum(v for k, v in O.energy.items() if k.endswith('Dissip'))
		return mechanical() / energy0 - 1, (momentum - momentum0).norm() / scale, 1 - translational / kinetic, dissipated / energy0, growth / energy0

	for seed in (1, 2, 3):
		changes = {}
		for kind in ('spheres', 'ellipsoids', 'cubes', 'mixed'):
			change, momentum, share, dissipated, growth = gas(kind, seed)
			changes[kind] = change
			print("%s gas, seed %d: energy %+.4f %%, momentum %.1e, rotational share %.3f" % (kind, seed, 100 * change, momentum, share))
			check(momentum < 1e-12, "%s gas, seed %d: momentum changed by %g of sum m|v|" % (kind, seed, momentum))
			check(abs(dissipated) < 1e-7, "%s gas, seed %d: O.energy books %g of the energy as dissipated" % (kind, seed, dissipated))
			if kind != 'spheres':
				check(0.3 <= share <= 0.6, "%s gas, seed %d: rotational share %.3f far from equipartition (1/2)" % (kind, seed, share))
			limit = max(2e-3, 3 * abs(changes['spheres']))
			check(abs(change) <= limit, "%s gas, seed %d: energy changed by %.4f %% (limit %.4f %%)" % (kind, seed, 100 * change, 100 * limit))
		if seed == 1:
			fine = gas('mixed', 1, dtFactor=0.25)[0]
			print("mixed gas, seed 1, dt/4: energy %+.4f %%" % (100 * fine))
			# converged: half the error at dt, or below the gases' spread at dt/4 (1e-4: |changes| of 0.5e-4 to 1.2e-4
			# at dt over the seeds, the sphere gas's included)
			check(
			        abs(fine) < max(0.5 * abs(changes['mixed']), 1e-4),
			        "mixed gas: %.4f %% at dt/4, %.4f %% at dt: no convergence" % (100 * fine, 100 * changes['mixed'])
			)

	total0 = []
	change, momentum, share, dissipated, growth = gas('mixed', 1, friction=0.5, rollingFriction=0.1, total0=total0)
	total = O.energy.total() / total0[0] - 1
	print("frictional mixed gas: energy %+.2f %%, largest growth %.1e, O.energy.total() %+.1e" % (100 * change, growth, total))
	check(change < -0.05, "frictional gas: energy changed by only %.4f %%: friction does not act" % (100 * change))
	check(growth <= 2e-4, "frictional gas: the mechanical energy grew by %g of the initial" % growth)
	check(abs(total) <= 1e-3, "frictional gas: O.energy.total() changed by %g of the initial energy" % total)


slowCheck('checkContactEnergy', _seEnergyCheck)
