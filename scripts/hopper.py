# -*- coding: utf-8
"""Discharge of ellipsoidal particles from a flat-bottom hopper (You & Zhao 2018, test 3), beside Beverloo's law.

Run (options after the script name; --help lists them):

    yade -n -x scripts/hopper.py [--model se|ms] [--aspect 1.5] [--particles 1200] [--orifice 0.05] [--out out/hopper] ...

or under yade-batch with scripts/tables/hopper.table (columns named like the options' attributes).

Protocol
--------
1. Hopper: a square box of :yref:`Facet` s, inner width ``hopperWidth`` [m], open at the top, whose flat bottom
   (the plane z = 0) has a square orifice of side ``orifice`` D0 [m] at its centre, closed by a gate (two facets
   covering it). Gravity g = 9.81 m/s^2 along -z. Walls, bottom and gate are made of the particles' material.
2. Fill: ``particles`` particles at random non-overlapping positions and uniformly random orientations
   (scenario.randomPlacement) in the box above the bottom, at a 20 % volume fraction, the box raised by 25 % steps
   until they all fit (scenario.randomPlacementInColumn; the walls are as high as this region). They fall and settle on the gate until the fall time sqrt(2 h / g) of the region has passed and the
   kinetic energy Ek < ``keThreshold`` M g d (M the total mass, d the volume-equivalent diameter), or for at most
   ``maxSettle`` seconds.
3. Bulk density rho_b of the settled fill: the mass of the particles centred below the mass-median centre height
   z_m, divided by W^2 z_m (the lower half of the bed, floor layer included, the loose surface layer left out).
4. Discharge: the gate facets are erased at t = 0 (result ``gateTime`` gives the simulation time). Every
   ``sampleInterval`` seconds the discharged mass -- the particles whose centre has passed below the orifice plane
   z = 0 -- is written to hopper.csv with the retained mass (centres in the box, z >= 0). Particles are erased once
   their centre is ``removalDepth`` d below the plane (their mass stays counted as discharged). The run ends when all
   particles are out, when no particle has left for ``stallTime`` seconds (the dead zones rest on the bottom, or an
   arch clogs the orifice: ``clogged`` is true when a particle rests centred over the orifice, inset by d/2, less
   than D0 above it), or after ``maxTime`` seconds.
5. Discharge rate W_sim [kg/s]: the slope of a least-squares line through the discharged mass m(t) over the samples
   with 0.2 m_f <= m <= 0.8 m_f (m_f the final discharged mass); ``rateHalves`` are the slopes over 20-50 % and
   50-80 %, whose agreement shows a steady regime.
6. Beverloo's correlation for a circular orifice of diameter D0 reads W = C rho_b sqrt(g) (D0 - k d)^(5/2), i.e.
   (4 C / pi) rho_b sqrt(g) A_e sqrt(D_e) with A_e, D_e the area and diameter of the orifice reduced by the empty
   annulus k d / 2. For the square orifice the reduced square of side D0 - k d has area (D0 - k d)^2 and hydraulic
   diameter 4 A / P = D0 - k d, hence ``beverlooRate`` W_B = (4 C / pi) rho_b sqrt(g) (D0 - k d)^(5/2), the square
   case of the rectangular-orifice form C' rho_b sqrt(g) (L - k d)(B - k d)^(3/2) with C' = 4 C / pi. Defaults
   C = 0.58 (``beverlooC``), k = 1.5 (``beverlooK``); d is the volume-equivalent diameter for every shape.

Measures (result.json, ``measured``): ``dischargeRate``, ``beverlooRate`` [kg/s], ``rateRatio`` (their ratio),
``rateHalves`` [kg/s], ``bulkDensity`` [kg/m^3], ``initialMass``, ``dischargedMass``, ``retainedMass`` [kg],
``massBalance`` ((discharged + retained) / initial - 1), ``escaped`` (particles out of the box but not through the
orifice), ``clogged``, ``endReason``, ``dischargeTime`` [s] (to the last particle out), ``gateTime``,
``settleTime`` [s], ``timeStep`` [s].
"""
import math
import os
import sys

import numpy as np

from yade import O, geom, utils

from superellipsoid import criticalTimeStep, engines
from superellipsoid import figures, scenario

GRAVITY = 9.81
"""Gravitational acceleration [m/s^2]."""

GENERATION_FILL = 0.2
"""Particle volume fraction of the generation region [-]."""

FIT_RANGE = (0.2, 0.8)
"""Shares of the final discharged mass bounding the rate fit."""

MIN_PARTICLES = 50
"""Fewest particles for a measurable discharge."""

EXTRA_OPTIONS = [
        ('--hopper-width', dict(type=scenario.positiveFloat, default=0.1, help="inner width of the square hopper [m]; default %(default)s")),
        ('--orifice', dict(type=scenario.positiveFloat, default=0.05, help="side D0 of the square orifice [m]; default %(default)s")),
        ('--beverloo-c', dict(type=scenario.positiveFloat, default=0.58, help="Beverloo's C [-]; default %(default)s")),
        ('--beverloo-k', dict(type=scenario.nonNegativeFloat, default=1.5, help="Beverloo's k [-]; default %(default)s")),
        ('--removal-depth', dict(type=scenario.positiveFloat, default=3.0, help="particles are erased this many d below the orifice; default %(default)s")),
        ('--sample-interval', dict(type=scenario.positiveFloat, default=0.01, help="time between discharge samples [s]; default %(default)s")),
        ('--stall-time', dict(type=scenario.positiveFloat, default=0.25, help="end when no particle left for this long [s]; default %(default)s")),
        ('--max-time', dict(type=scenario.positiveFloat, default=6.0, help="longest discharge [s]; default %(default)s")),
        ('--max-settle', dict(type=scenario.positiveFloat, default=1.5, help="longest filling and settling [s]; default %(default)s")),
        ('--ke-threshold', dict(type=scenario.positiveFloat, default=5e-4, help="settled when Ek / (M g d) is below; default %(default)s")),
]


def parseAndValidate():
	"""Options of the run (scenario.parseOptions plus the hopper's); exit with a message on an impossible geometry."""
	options = scenario.parseOptions(__doc__.splitlines()[0], EXTRA_OPTIONS, defaults={'out': 'out/hopper', 'particles': 1200, 'young': 1e6})
	length = 2 * max(options.halfLengths)
	problems = []
	if options.orifice <= length:
		problems.append("the orifice %.4g m is not wider than the particles' length %.4g m" % (options.orifice, length))
	if options.orifice <= options.beverlooK * options.diameter:
		problems.append(
		        "the orifice %.4g m is not wider than k d = %.4g m (Beverloo's law is void)" % (options.orifice, options.beverlooK * options.diameter)
		)
	if options.hopperWidth < options.orifice + 2 * length:
		problems.append(
		        "the hopper width %.4g m leaves no bottom ledge of one particle length around the %.4g m orifice" %
		        (options.hopperWidth, options.orifice)
		)
	if options.particles < MIN_PARTICLES:
		problems.append("%d particles are too few (at least %d)" % (options.particles, MIN_PARTICLES))
	if options.removalDepth * options.diameter <= length:
		problems.append("--removal-depth %g d does not exceed the particle length" % options.removalDepth)
	if problems:
		sys.exit("hopper.py: impossible geometry: " + "; ".join(problems))
	return options


def rectangle(x0, x1, y0, y1, material):
	"""Two facets covering the rectangle [x0, x1] x [y0, y1] [m] of the plane z = 0."""
	corners = [(x0, y0, 0), (x1, y0, 0), (x1, y1, 0), (x0, y1, 0)]
	return [utils.facet([corners[0], corners[1], corners[2]], material=material), utils.facet([corners[0], corners[2], corners[3]], material=material)]


def buildHopper(options, material, height):
	"""Append walls (height [m]), bottom and gate; return the gate's facet ids."""
	half, hole = options.hopperWidth / 2, options.orifice / 2
	walls = geom.facetBox((0, 0, height / 2), (half, half, height / 2), wallMask=15, material=material, color=(0.6, 0.6, 0.6), wire=True)
	bottom = (
	        rectangle(-half, -hole, -half, half, material) + rectangle(hole, half, -half, half, material) + rectangle(-hole, hole, -half, -hole, material) +
	        rectangle(-hole, hole, hole, half, material)
	)
	O.bodies.append(walls + bottom)
	return O.bodies.append(rectangle(-hole, hole, -hole, hole, material))


def fill(options, material, rng):
	"""Generate the particles above the closed gate (module docstring, step 2); return (ids, region height [m])."""
	half = options.hopperWidth / 2
	height = options.particles * scenario.particleVolume(options) / (GENERATION_FILL * options.hopperWidth**2)
	shapeIndices = (options.shapeIndex, options.shapeIndex) if options.model == 'se' else (2.0, 2.0)
	centres, orientations, height = scenario.randomPlacementInColumn(
	        options.particles, options.halfLengths, shapeIndices, (-half, -half, 0), (half, half, height), rng, gap=0.01 * options.diameter
	)
	return [scenario.addParticle(options.model, c, q, options, material) for c, q in zip(centres, orientations)], height


def settle(options, ids, height, writer):
	"""Run until settled (module docstring, step 2), checking every 0.02 s; return (settled, time taken [s])."""
	start = O.time
	scale = sum(O.bodies[i].state.mass for i in ids) * GRAVITY * options.diameter
	fallTime = math.sqrt(2 * height / GRAVITY)
	while O.time - start < options.maxSettle:
		O.run(max(1, int(0.02 / O.dt)), True)
		ratio = scenario.kineticEnergy(ids) / scale
		if O.time - start > fallTime and ratio < options.keThreshold:
			return True, O.time - start
		writer.progress((O.time - start) / options.maxSettle, ids, "settling: Ek/(M g d) = %.2e (ETA: the settling limit at most)" % ratio)
	return False, O.time - start


def bulkDensity(ids, width):
	"""Bulk density [kg/m^3] of the lower half of the bed (module docstring, step 3) in the hopper of width [m]."""
	centres, masses = scenario.centresAndMasses(ids)
	order = np.argsort(centres[:, 2])
	cumulative = np.cumsum(masses[order])
	median = centres[order[np.searchsorted(cumulative, 0.5 * cumulative[-1])], 2]
	return float(masses[centres[:, 2] <= median].sum() / (width**2 * median))


def beverlooRate(options, density):
	"""Beverloo's discharge rate [kg/s] through the square orifice (module docstring, step 6) for bulk density [kg/m^3]."""
	reduced = options.orifice - options.beverlooK * options.diameter
	return 4 * options.beverlooC / math.pi * density * math.sqrt(GRAVITY) * reduced**2.5


def partition(ids, options, height):
	"""Split the particles `ids` by centre: (below the orifice plane, in the box, elsewhere) as lists of ids."""
	half = options.hopperWidth / 2
	below, inside, outside = [], [], []
	for i in ids:
		x, y, z = O.bodies[i].state.pos
		if z < 0:
			below.append(i)
		elif abs(x) <= half and abs(y) <= half and z <= height:
			inside.append(i)
		else:
			outside.append(i)
	return below, inside, outside


def isClogged(ids, options):
	"""Whether a particle rests centred over the orifice (inset by d/2), less than D0 above it: an arch."""
	inset = options.orifice / 2 - options.diameter / 2
	return any(abs(p[0]) < inset and abs(p[1]) < inset and 0 <= p[2] < options.orifice for p in (O.bodies[i].state.pos for i in ids))


def discharge(options, ids, gate, height, writer):
	"""Open the gate and run the discharge (module docstring, step 4); return (times [s], discharged masses [kg], state dict)."""
	for i in gate:
		O.bodies.erase(i)
	gateTime, removedMass, lastExit = O.time, 0.0, 0.0
	stepsPerSample = max(1, int(round(options.sampleInterval / O.dt)))
	times, masses, alive = [0.0], [0.0], list(ids)
	snapshots = Snapshots(os.path.join(options.out, 'hopper-discharge.png'), options, sum(O.bodies[i].state.mass for i in ids))
	snapshots.maybeTake(0.0, 0.0, alive)
	while True:
		O.run(stepsPerSample, True)
		t = O.time - gateTime
		below, inside, outside = partition(alive, options, height)
		discharged = removedMass + sum(O.bodies[i].state.mass for i in below)
		retained = sum(O.bodies[i].state.mass for i in inside)
		for i in below:
			if O.bodies[i].state.pos[2] < -options.removalDepth * options.diameter:
				removedMass += O.bodies[i].state.mass
				O.bodies.erase(i, True)
				alive.remove(i)
		if discharged > masses[-1]:
			lastExit = t
		times.append(t)
		masses.append(discharged)
		writer.series(
		        'hopper', t=t, discharged=discharged, retained=retained, particlesInHopper=len(inside), kineticEnergy=scenario.kineticEnergy(alive)
		)
		writer.maybeSnapshot(alive)
		snapshots.maybeTake(t, discharged, alive)
		reason = 'empty' if not inside else 'stalled' if t - lastExit > options.stallTime else 'maxTime' if t >= options.maxTime else None
		if reason:
			return np.array(times), np.array(masses), {
			        'endReason': reason,
			        'retainedMass': retained,
			        'dischargedMass': discharged,
			        'escaped': len(outside),
			        'clogged': reason != 'empty' and isClogged(inside, options),
			        'dischargeTime': lastExit,
			        'gateTime': gateTime,
			}
		if len(times) % 10 == 0:
			writer.progress(
			        discharged / (discharged + retained), alive,
			        "discharge: %.3f kg out, %d particles in the hopper (ETA: if all leave)" % (discharged, len(inside))
			)


class Snapshots:
	"""hopper-discharge.png: the hopper seen from the front when the gate opens and when a third and two thirds of
	the initial mass have left (particle outlines, hopper walls), redrawn as each is taken."""
	MARKS = (0.0, 1 / 3, 2 / 3)

	def __init__(self, path, options, initialMass):
		self.path, self.options, self.initialMass, self.taken = path, options, initialMass, []

	def maybeTake(self, t, discharged, ids):
		if len(self.taken) < len(self.MARKS) and discharged >= self.MARKS[len(self.taken)] * self.initialMass:
			self.taken.append((t, discharged, figures.projectedShapes(ids)))
			self.draw()

	def draw(self):
		figure, panels = figures.newFigure(len(self.MARKS), width=3.2, height=4.2)
		half, reach = self.options.hopperWidth / 2, max(self.options.halfLengths)
		for panel, (t, discharged, shapes) in zip(panels, self.taken):
			figures.drawShapes(panel, shapes)
			for side in (-1, 1):
				panel.plot([side * half, side * half, side * self.options.orifice / 2], [panel.get_ylim()[1], 0, 0], color='k', linewidth=1.5)
			panel.set_xlim(-half - reach, half + reach)
			panel.set_title('t = %.3f s, %.0f %% out' % (t, 100 * discharged / self.initialMass), fontsize=9)
		for panel in panels[len(self.taken):]:
			panel.axis('off')
		figures.save(figure, self.path)


def massFigure(path, times, masses, rate, predicted):
	"""hopper-mass.png: discharged mass over time, the fitted rate over FIT_RANGE of the final mass and Beverloo's
	line (same point at the middle of the fit, Beverloo's slope)."""
	figure, (panel,) = figures.newFigure(1, width=6, height=4)
	panel.plot(times, masses, color='C0', label='discharged mass')
	chosen = (masses >= FIT_RANGE[0] * masses[-1]) & (masses <= FIT_RANGE[1] * masses[-1])
	if chosen.sum() >= 3 and math.isfinite(rate):
		middle = np.array([times[chosen].mean(), masses[chosen].mean()])  # a least-squares line passes through it
		span = np.array([times[chosen].min(), times[chosen].max()])
		panel.plot(span, middle[1] + rate * (span - middle[0]), '--', color='C3', label='fit, %.3g kg/s' % rate)
		panel.plot(span, middle[1] + predicted * (span - middle[0]), ':', color='k', label='Beverloo, %.3g kg/s' % predicted)
	panel.set_xlabel('time since the gate opened [s]')
	panel.set_ylabel('discharged mass [kg]')
	panel.legend(loc='upper left', fontsize=8)
	return figures.save(figure, path)


def dischargeRates(times, masses):
	"""(rate [kg/s] over FIT_RANGE of the final mass, [rate over its first half, rate over its second half]); NaN
	where fewer than 3 samples fall in the range."""
	final = masses[-1]

	def slope(low, high):
		chosen = (masses >= low * final) & (masses <= high * final)
		return float(np.polyfit(times[chosen], masses[chosen], 1)[0]) if chosen.sum() >= 3 else math.nan

	middle = 0.5 * sum(FIT_RANGE)
	return slope(*FIT_RANGE), [slope(FIT_RANGE[0], middle), slope(middle, FIT_RANGE[1])]


def main():
	options = parseAndValidate()
	O.reset()
	rng = scenario.seedGenerators(options.seed)
	material = scenario.createMaterial(options)
	ids, height = fill(options, material, rng)
	wallTop = height + 2 * max(options.halfLengths)
	gate = buildHopper(options, material, wallTop)
	O.engines = engines(
	        gravity=(0, 0, -GRAVITY), restitution=options.restitution, rollingFriction=options.rollingFriction, twistingResistance=bool(options.twisting)
	)
	O.dt = criticalTimeStep()
	writer = scenario.ResultWriter(options.out, options, vtkEvery=options.vtkEvery)
	print(
	        "hopper: %d %s particles, half-lengths %s m, hopper %.4g m wide, orifice %.4g m, dt = %.3g s" %
	        (len(ids), options.model, options.halfLengths, options.hopperWidth, options.orifice, O.dt),
	        flush=True
	)
	settled, settleTime = settle(options, ids, height, writer)
	density = bulkDensity(ids, options.hopperWidth)
	initialMass = sum(O.bodies[i].state.mass for i in ids)
	times, masses, state = discharge(options, ids, gate, wallTop, writer)
	rate, halves = dischargeRates(times, masses)
	predicted = beverlooRate(options, density)
	measured = dict(
	        state,
	        dischargeRate=rate,
	        rateHalves=halves,
	        beverlooRate=predicted,
	        rateRatio=rate / predicted,
	        bulkDensity=density,
	        initialMass=initialMass,
	        massBalance=(state['dischargedMass'] + state['retainedMass']) / initialMass - 1,
	        settled=settled,
	        settleTime=settleTime,
	        timeStep=O.dt
	)
	if options.vtkEvery:
		writer.snapshot([i for i in ids if O.bodies[i] is not None])
	result = writer.finish(measured, ids)
	massFigure(os.path.join(options.out, 'hopper-mass.png'), times, masses, rate, predicted)
	print("hopper result (%s): %d steps, wall time %.1f s (%.3g ms/step)" % (options.out, result['steps'], result['wallTime'], 1e3 * result['timePerStep']))
	for key in (
	        'dischargeRate', 'beverlooRate', 'rateRatio', 'rateHalves', 'bulkDensity', 'initialMass', 'dischargedMass', 'retainedMass', 'massBalance',
	        'endReason', 'clogged', 'escaped'
	):
		print("  %-15s %s" % (key, scenario.formatMeasured(result, key)))


main()
