# -*- coding: utf-8
"""Packing of ellipsoidal particles poured into a rectangular container (You & Zhao 2018, test 1).

Run (options after the script name; --help lists them):

    yade -n -x scripts/packing.py [--model se|ms] [--aspect 1.5] [--particles 200] [--out out/packing] ...

or under yade-batch with scripts/tables/packing.table (columns named like the options' attributes).

Protocol
--------
1. Container: a square box of inner width ``width`` volume-equivalent diameters D, made of five :yref:`Wall`s
   (floor z = 0, sides x = 0, W and y = 0, W; infinite planes, so no particle can leave through an edge).
2. Generation: ``particles`` particles at random non-overlapping positions and uniformly random orientations
   (scenario.randomPlacement) in the region above the floor of height N V / (0.2 W^2) (a loose 20 % fill) plus
   one particle's bounding-box diagonal, raised by 25 % steps until they all fit (scenario.randomPlacementInColumn:
   long rods, aspect 3, do not fit at 20 %).
3. Pouring and settling under gravity g = 9.81 m/s^2 with Hertz-Mindlin contacts (restitution sets the viscous
   damping) and no numerical damping unless ``--damping``. Every ``checkEvery`` steps the time series is written
   (kinetic energy ratio, unbalanced force, coordination number, and YADE's energy balance from the start: gravity's
   work, the energy dissipated so far, ``energyImbalance``). The bed is *settled* once the fall time
   sqrt(2 z_top / g) of the generation region has passed and both the kinetic energy relative to the potential
   energy scale, Ek / (M g D) (M the total mass), is below ``keThreshold`` and YADE's unbalanced force is below
   ``unbalancedThreshold``; the run also stops at ``maxTime`` (``settled`` is then false).
4. Measures (result.json, ``measured``):

   * ``bedHeight`` [m]: mean over the columns of a grid of cells of side ~D on the floor of the highest top extent
     (centre z plus support extent along +z) of the particles centred in that column; ``bedTop``: the highest one;
   * ``packingFraction``: total particle volume / (W^2 bedHeight) (whole bed);
   * ``packingFractionCentral``: volume fraction in the central region, which excludes a layer of ``wallLayer`` D
     at the four sides, the floor and the bed surface (bedHeight); partial particle volumes are counted by sampling
     a regular grid of points of spacing ``sampleSpacing`` D (each point inside a particle counts);
   * for ms also ``solidFraction`` and ``solidFractionCentral``: the same with the clump's own volume (union of the
     member spheres) instead of the ellipsoid's (the se values equal the packing fractions);
   * ``coordinationNumber``: mean number of particle-particle contacts with a non-zero normal force per particle (clump
     pairs counted once); ``coordinationNumberCentral``: the same over the particles centred in the central region;
   * ``orderParameter`` = <P2(cos theta)>, theta between the particle axis (long axis of a prolate, short axis of an oblate)
     and the vertical; ``nematicOrder``, ``director``, ``directorTilt`` (scenario.orderParameters); null for spheres;
   * ``settled``, ``settleTime`` [s], ``keRatio``, ``unbalancedForce``, ``escaped`` (particles centred outside the
     container), ``timeStep`` [s];
   * ``energy``: YADE's energy tracker at the end (scenario.energyBalance: its terms [J], their total, the external
     work and ``imbalance``, the change of the total over the work gravity did: 0 when energy is conserved).
"""
import argparse
import math
import os

import numpy as np

from yade import O, utils
from yade.wrapper import PolySuperellipsoid

from superellipsoid import criticalTimeStep, engines
from superellipsoid import figures, scenario

GRAVITY = 9.81
"""Gravitational acceleration [m/s^2]."""

GENERATION_FILL = 0.2
"""Particle volume fraction of the generation region [-]."""

EXTRA_OPTIONS = [
        ('--width', dict(type=scenario.positiveFloat, default=8.0, help="container inner width in diameters D; default %(default)s")),
        ('--damping', dict(type=scenario.dampingValue, default=0.0, help="NewtonIntegrator numerical damping in [0, 1); default %(default)s")),
        ('--ke-threshold', dict(type=scenario.positiveFloat, default=1e-5, help="settled when Ek / (M g D) is below; default %(default)s")),
        ('--unbalanced-threshold', dict(type=scenario.positiveFloat, default=0.02, help="settled when the unbalanced force is below; default %(default)s")),
        ('--max-time', dict(type=scenario.positiveFloat, default=2.0, help="simulated time limit [s]; default %(default)s")),
        ('--check-every', dict(type=scenario.positiveInt, default=250, help="steps between checks, time-series rows and progress lines; default %(default)s")),
        ('--wall-layer', dict(type=scenario.nonNegativeFloat, default=1.0, help="layer excluded from the central region, in D; default %(default)s")),
        ('--sample-spacing', dict(type=scenario.positiveFloat, default=0.1, help="sampling grid spacing of the central fraction, in D; default %(default)s")),
]


def buildScene(options):
	"""Create walls, particles, engines and the time step; return (particle ids, width W [m], generation top [m])."""
	O.reset()
	rng = scenario.seedGenerators(options.seed)
	material = scenario.createMaterial(options)
	width = options.width * options.diameter
	O.bodies.append(
	        [
	                utils.wall((0, 0, 0), axis=2, sense=1, material=material),
	                utils.wall((0, 0, 0), axis=0, sense=1, material=material),
	                utils.wall((width, 0, 0), axis=0, sense=-1, material=material),
	                utils.wall((0, 0, 0), axis=1, sense=1, material=material),
	                utils.wall((0, width, 0), axis=1, sense=-1, material=material),
	        ]
	)
	gap = 0.01 * options.diameter
	height = options.particles * scenario.particleVolume(options) / (GENERATION_FILL * width * width) + 2 * (np.linalg.norm(options.halfLengths) + gap)
	centres, orientations, height = scenario.randomPlacementInColumn(
	        options.particles, options.halfLengths, (options.shapeIndex, options.shapeIndex), (0, 0, 0), (width, width, height), rng, gap
	)
	ids = [scenario.addParticle(options.model, centre, orientation, options, material) for centre, orientation in zip(centres, orientations)]
	O.engines = engines(
	        gravity=(0, 0, -GRAVITY),
	        damping=options.damping,
	        restitution=options.restitution,
	        rollingFriction=options.rollingFriction,
	        twistingResistance=bool(options.twisting)
	)
	O.dt = criticalTimeStep()
	return ids, width, height


def settle(options, ids, writer, generationTop):
	"""Run until settled (see the module docstring) or maxTime; return (settled, keRatio, unbalanced force, energy
	balance)."""
	energyScale = sum(O.bodies[i].state.mass for i in ids) * GRAVITY * options.diameter
	fallTime = math.sqrt(2 * generationTop / GRAVITY)
	reference = scenario.startEnergyTracking()
	while True:
		O.run(options.checkEvery, True)
		keRatio = scenario.kineticEnergy(ids) / energyScale
		unbalanced = scenario.unbalancedForce()
		energy = scenario.energyBalance(reference)
		writer.series(
		        'settling',
		        t=O.time,
		        keRatio=keRatio,
		        unbalancedForce=unbalanced,
		        coordination=scenario.coordinationNumber(ids),
		        gravityWork=-energy['terms']['gravWork'],
		        dissipated=sum(v for k, v in energy['terms'].items() if k.endswith('Dissip') or k == 'nonviscDamp'),
		        energyImbalance=energy['imbalance']
		)
		writer.maybeSnapshot(ids)
		settled = O.time > fallTime and keRatio < options.keThreshold and unbalanced < options.unbalancedThreshold
		if settled or O.time >= options.maxTime:
			return settled, keRatio, unbalanced, energy
		writer.progress(O.time / options.maxTime, ids, "Ek/(MgD) = %.2e  unbalanced = %.3f  (ETA: to maxTime at most)" % (keRatio, unbalanced))


def topExtents(ids):
	"""(M, 3) array of particle centres [m] and (M,) array of their highest points z [m]."""
	centres = np.array([list(O.bodies[i].state.pos) for i in ids])
	tops = centres[:, 2] + np.array([scenario.supportExtent(O.bodies[i], (0, 0, 1)) for i in ids])
	return centres, tops


def bedHeight(centres, tops, width, diameter):
	"""Mean over floor columns (a grid of cells of side ~diameter) of the highest particle top in each column [m]."""
	cells = max(1, int(round(width / diameter)))
	column = np.clip((centres[:, :2] / width * cells).astype(int), 0, cells - 1)
	highest = {}
	for (i, j), top in zip(map(tuple, column), tops):
		highest[(i, j)] = max(top, highest.get((i, j), -np.inf))
	return float(np.mean(list(highest.values())))


def sampledFraction(ids, lower, upper, spacing, solid):
	"""Volume fraction [-] of the box [lower, upper] inside particles, from a cell-centred grid of points [m]."""
	return float(coveredGrid(ids, lower, upper, spacing, solid).mean())


def coveredGrid(ids, lower, upper, spacing, solid):
	"""Which points of a cell-centred grid of spacing ~`spacing` [m] over the box [lower, upper] [m] lie inside a
	particle (a boolean array indexed x, y, z).

	Each particle tests only the grid points within its bounding sphere's box; a point covered twice counts once.
	"""
	lower, upper = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
	shape = np.maximum(1, np.round((upper - lower) / spacing).astype(int))
	step = (upper - lower) / shape
	covered = np.zeros(shape, dtype=bool)
	for i in ids:
		body = O.bodies[i]
		centre = np.array(body.state.pos)
		reach = particleReach(body)
		first = np.clip(np.floor((centre - reach - lower) / step - 0.5).astype(int), 0, shape)
		last = np.clip(np.ceil((centre + reach - lower) / step + 0.5).astype(int), 0, shape)
		if np.any(last <= first):
			continue
		axes = [lower[k] + step[k] * (np.arange(first[k], last[k]) + 0.5) for k in range(3)]
		points = np.stack(np.meshgrid(*axes, indexing='ij'), axis=-1).reshape(-1, 3)
		inside = scenario.insideParticle(body, points, solid=solid).reshape([len(a) for a in axes])
		covered[first[0]:last[0], first[1]:last[1], first[2]:last[2]] |= inside
	return covered


def fractionProfile(ids, width, top, spacing):
	"""(heights [m], packing fraction [-] of the horizontal layer of the whole container at each height) from the
	floor to `top` [m], layers `spacing` [m] apart."""
	covered = coveredGrid(ids, (0, 0, 0), (width, width, top), spacing, solid=False)
	heights = (np.arange(covered.shape[2]) + 0.5) * top / covered.shape[2]
	return heights, covered.mean(axis=(0, 1))


def bedFigure(path, options, ids, width, measured):
	"""packing-bed.png: the bed seen from the front (outlines of the particles, container, bed height) beside the
	packing-fraction profile over height (whole cross-section; sampled at twice the central region's spacing)."""
	figure, (bed, profile) = figures.newFigure(2)
	figures.drawParticles(bed, ids, axes=(0, 2))
	top = max(measured['bedTop'], measured['bedHeight'])
	bed.plot([0, 0, width, width], [1.1 * top, 0, 0, 1.1 * top], color='k', linewidth=1.5)
	bed.axhline(measured['bedHeight'], color='C3', linestyle='--', linewidth=1, label='bed height')
	bed.legend(loc='upper right', fontsize=8)
	particle = options.shape if options.polyHalfLengths else '%s, aspect %g' % (options.model, options.aspect)
	bed.set_title('%s, %d particles' % (particle, len(ids)), fontsize=10)
	heights, fraction = fractionProfile(ids, width, top, 2 * options.sampleSpacing * options.diameter)
	profile.plot(fraction, heights, color='C0')
	profile.axhline(measured['bedHeight'], color='C3', linestyle='--', linewidth=1, label='bed height')
	if isinstance(measured['packingFractionCentral'], float):
		profile.axvline(measured['packingFractionCentral'], color='C2', linestyle=':', label='central region')
	profile.set_xlabel('packing fraction of the layer [-]')
	profile.set_ylabel('z [m]')
	profile.set_xlim(0, 1)
	profile.set_ylim(bed.get_ylim())
	profile.legend(loc='upper right', fontsize=8)
	return figures.save(figure, path)


def particleReach(body):
	"""Bound [m] of the distance from the particle centre to its surface: half the diagonal of its local bounding box (a
	poly-super-ellipsoid's enclosing radius)."""
	if isinstance(body.shape, PolySuperellipsoid):
		return body.shape.boundingRadius()
	_, half, _ = scenario.particleFrame(body)
	return float(np.linalg.norm(half))


def measure(options, ids, width):
	"""The measured quantities of the settled bed (module docstring), as a dict."""
	centres, tops = topExtents(ids)
	height = bedHeight(centres, tops, width, options.diameter)
	layer = options.wallLayer * options.diameter
	lower, upper = np.array([layer, layer, layer]), np.array([width - layer, width - layer, height - layer])
	emptyRegion = scenario.Undefined(
	        "the central region is empty: bed height %.4g m, container width %.4g m, wall layer %.4g m; use more particles or a "
	        "thinner --wall-layer" % (height, width, layer)
	) if np.any(upper <= lower) else None
	spacing = options.sampleSpacing * options.diameter
	central = [i for i, c in zip(ids, centres) if np.all(c >= lower) and np.all(c <= upper)]
	pairs = scenario.contactPairs(ids)
	centralSet = set(central)
	result = {
	        'bedHeight': height,
	        'bedTop': float(tops.max()),
	        'packingFraction': len(ids) * scenario.particleVolume(options) / (width * width * height),
	        'packingFractionCentral': emptyRegion or sampledFraction(ids, lower, upper, spacing, solid=False),
	        'coordinationNumber': scenario.coordinationNumber(ids),
	        'coordinationNumberCentral':
	                (
	                        sum((a in centralSet) + (b in centralSet) for a, b in pairs) /
	                        len(central) if central else scenario.Undefined("no particle is centred in the central region")
	                ),
	        'centralParticles': len(central),
	        'escaped': int(np.sum(np.any(centres[:, :2] < 0, axis=1) | np.any(centres[:, :2] > width, axis=1) | (centres[:, 2] < 0))),
	        'timeStep': O.dt,
	}
	if options.model == 'ms':
		result['solidFraction'] = len(ids) * scenario.particleVolume(options, solid=True) / (width * width * height)
		result['solidFractionCentral'] = emptyRegion or sampledFraction(ids, lower, upper, spacing, solid=True)
	if options.aspect != 1:
		result.update(scenario.orderParameters([scenario.particleAxis(O.bodies[i]) for i in ids]))
	else:
		result['orderParameter'] = None  # spheres have no axis
	return result


def main():
	options = scenario.parseOptions(__doc__.splitlines()[0], EXTRA_OPTIONS, defaults={'out': 'out/packing', 'particles': 400})
	ids, width, generationTop = buildScene(options)
	writer = scenario.ResultWriter(options.out, options, vtkEvery=options.vtkEvery)
	print(
	        "packing: %d %s particles, half-lengths %s m, container %.4g m wide, dt = %.3g s" % (len(ids), options.model, options.halfLengths, width, O.dt),
	        flush=True
	)
	writer.maybeSnapshot(ids)
	settled, keRatio, unbalanced, energy = settle(options, ids, writer, generationTop)
	measured = measure(options, ids, width)
	measured.update(settled=settled, settleTime=O.time, keRatio=keRatio, unbalancedForce=unbalanced, energy=energy)
	if options.vtkEvery:
		writer.snapshot(ids)
	result = writer.finish(measured, ids)
	bedFigure(os.path.join(options.out, 'packing-bed.png'), options, ids, width, measured)
	print(
	        "packing result (%s): settled %s at t = %.3f s after %d steps, wall time %.1f s (%.3g ms/step)" %
	        (options.out, settled, O.time, result['steps'], result['wallTime'], 1e3 * result['timePerStep'])
	)
	for key in (
	        'packingFraction', 'packingFractionCentral', 'solidFraction', 'solidFractionCentral', 'coordinationNumber', 'coordinationNumberCentral',
	        'orderParameter', 'nematicOrder', 'escaped'
	):
		if key in measured:
			print("  %-24s %s" % (key, scenario.formatMeasured(result, key)))


main()
