# -*- coding: utf-8
# The scene of checkMpiDomains, run serially (yade -n -x mpiScene.py serial CASE OUT) or on every rank of
# mpiexec -np 3 (mode mpi, mpirun with the scene merged back on the master), which then writes the particles' final
# positions and masses to OUT. Cases: 'facets' (super-ellipsoids and spheres falling into a facet box on a wall
# floor, contacts from the first step), 'realloc' (the same with mpy reallocating bodies between the subdomains),
# 'clumps' (5-sphere clumps). (Its name must not end in mpy.py: mpy's spawn mode mistakes such a script for itself.)
import random
import sys

from yade import O, geom, utils
from yade.minieigenHP import Quaternion, Vector3

from superellipsoid import criticalTimeStep, engines, multisphere, polySuperellipsoid, prepareForMpy, superellipsoid

mode, case, out = sys.argv[1:4]
STEPS = 600
HALF = (0.01, 0.006, 0.006)
GRAIN = (0.011, 0.008, 0.007, 0.005, 0.006, 0.005)  # a poly-super-ellipsoid with products of inertia (a rotated frame)
generator = random.Random(3)

O.bodies.append(utils.wall((0, 0, 0), axis=2, sense=1))
O.bodies.append(geom.facetBox((0.1, 0.02, 0.05), (0.1, 0.02, 0.05), wallMask=15))
particles = []
for i in range(8):
	for k in range(3):
		centre = Vector3(0.012 + 0.022 * i, 0.02, 0.0065 + 0.0125 * k)
		axis = Vector3(generator.random(), generator.random(), generator.random()).normalized()
		orientation = Quaternion(axis, generator.uniform(0, 0.3))
		if case == 'clumps':
			particles.append(multisphere(centre, HALF, 5, orientation))
		elif (i + k) % 4 == 3:
			particles.append(O.bodies.append(utils.sphere(centre, 0.006)))
		elif case == 'poly':
			particles.append(O.bodies.append(polySuperellipsoid(centre, GRAIN, (3, 2.5), orientation=orientation)))
		else:
			particles.append(O.bodies.append(superellipsoid(centre, HALF, orientation=orientation)))
		O.bodies[particles[-1]].state.vel = Vector3(generator.uniform(-0.3, 0.3), 0, -0.4)
O.engines = engines(gravity=(0, 0, -9.81), restitution=0.5)
O.dt = criticalTimeStep()

if mode == 'serial':
	O.run(STEPS, True)
else:
	from yade import mpy as mp
	for i in particles:
		side = 1 if O.bodies[i].state.pos[0] < 0.1 else 2
		O.bodies[i].subdomain = side
		for member in (O.bodies[i].shape.members if O.bodies[i].isClump else []):
			O.bodies[member].subdomain = side
	prepareForMpy()
	if case in ('realloc', 'poly'):
		mp.REALLOCATE_FREQUENCY = 2
	mp.mpirun(STEPS, withMerge=True)

if mode == 'serial' or mp.rank == 0:
	with open(out, 'w', encoding='utf-8') as handle:
		for i in particles:
			body = O.bodies[i]
			handle.write('%d %.17g %.17g %.17g %.17g\n' % ((i,) + tuple(body.state.pos) + (body.state.mass,)))
	print(
	        "mpiScene: %s %s: %d particles written to %s after %d steps, %d real contacts" %
	        (mode, case, len(particles), out, O.iter, O.interactions.countReal())
	)
