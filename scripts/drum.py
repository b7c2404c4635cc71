# -*- coding: utf-8
"""Ellipsoidal particles in a horizontal rotating drum (You & Zhao 2018, test 2): dynamic angle of repose, torque.

Run (options after the script name; --help lists them):

    yade -n -x scripts/drum.py [--model se|ms] [--aspect 1.5] [--rpm 30] [--fill 0.35] [--out out/drum] ...

or under yade-batch with scripts/tables/drum.table (columns named like the options' attributes).

Protocol
--------
1. Drum: a closed cylinder of :yref:`Facet` s (``yade.geom.facetCylinder``, both end caps) of inner diameter
   ``drumDiameter`` and length ``drumLength`` [m], axis along y through the origin, gravity g = 9.81 m/s^2 along -z.
   Its mantle has max(24, ceil(pi D_drum / d)) flat sides (about one particle diameter d each); the drum is made of
   the particles' material. Particles are kept at least one half-length from the flat sides (the inscribed radius).
2. Fill: N = round(fill phi0 pi R^2 L / V) particles of volume V, phi0 = ``solidFraction`` being the assumed solid
   fraction of the bed (the measured fill is reported). They are generated in batches: random non-overlapping
   positions and uniformly random orientations (scenario.randomPlacement) at a 20 % volume fraction in the largest
   axis-aligned box inside the drum above the current bed top (half as many while they do not fit), then falling for
   sqrt(2 h / g), h the batch's height above the drum bottom; the next batch goes above the new bed top. Then the bed
   settles in the still drum until the kinetic energy Ek < ``keThreshold`` M g d (M the bed's mass). The poured bed
   heaps in the middle, so fills above about 0.6-0.7 may not be reachable in small drums: the run then stops with a
   message.
3. Rotation: a :yref:`RotationEngine` prescribes the facets' rigid rotation about +y at omega = 2 pi rpm / 60 (a
   kinematic drum: positions follow the exact rotation, velocities are omega x r). Froude number Fr = omega^2 R / g.
4. Every 1 / ``samplesPerRev`` of a revolution (drum.csv): the free-surface angle (below), the centroid angle and
   the driving torque.

   * Free-surface angle: in the cross-section (x horizontal, z vertical) the particle centres are binned along x in
     bins one d wide; the highest centre of each bin is the upper envelope; a least-squares line is fitted to the
     envelope points whose bins lie in the central ``fitFraction`` of the occupied span of x (the ends, where the
     surface meets the wall, are left out); the angle is atan of its slope, positive when the surface rises on the
     side the drum lifts.
   * Centroid angle: the angle between the vertical and the line from the axis to the bed's centre of mass (for a
     flat surface that line is perpendicular to it, so this equals the surface angle; a cross-check free of binning).
   * Driving torque: the torque about the axis that the motor applies to keep the rate, minus the sum over all drum
     facets of (r - axis) x f + t (contact forces and torques of the particles on the facets), positive in the
     sense of rotation. Steady, it balances the weight's moment about the axis, M g |x_cm| (``torqueFromWeight``).
5. Steady state: the samples are grouped in windows of a quarter revolution; the flow is steady once at least a
   quarter revolution has run and the mean surface angle of the last window differs from that of the previous one by
   less than ``steadyTolerance`` degrees. Then ``revolutions`` more revolutions are measured. Without a steady state
   within ``maxStartup`` revolutions the measurement starts anyway and ``steady`` is false.

Measures (result.json, ``measured``): ``angleOfRepose`` [deg] (mean over the measurement), ``angleStd``,
``angleHalves`` (means over its two halves), ``angleFromCentroid`` [deg], ``torque`` [N m] (mean driving torque),
``torqueStd``, ``torqueFromWeight`` [N m], ``steady``, ``startupTime`` [s] (rotation time to the steady state),
``measuredSamples``, ``froude``, ``bedMass`` [kg], ``settleTime`` [s], ``timeStep`` [s], ``energy`` (YADE's energy
tracker from the start of the rotation, scenario.energyBalance: its terms [J], the external work of gravity and of the
drum's facets, ``boundaryWork``, and ``imbalance``, the change of the total over that work: 0 when energy is conserved).
"""
import argparse
import math
import os
import sys

import numpy as np

from yade import O, geom
from yade.minieigenHP import Quaternion
from yade.wrapper import RotationEngine

from superellipsoid import criticalTimeStep, engines
from superellipsoid import figures, scenario

GRAVITY = 9.81
"""Gravitational acceleration [m/s^2]."""

GENERATION_FILL = 0.2
"""Particle volume fraction of each generation batch [-]."""

MIN_PARTICLES = 20
"""Fewest particles for which a free surface can be measured."""


def fraction(text):
	"""argparse type: a float strictly between 0 and 1."""
	value = float(text)
	if not (math.isfinite(value) and 0 < value < 1):
		raise argparse.ArgumentTypeError("must be in (0, 1), got %r" % (text,))
	return value


EXTRA_OPTIONS = [
        ('--drum-diameter', dict(type=scenario.positiveFloat, default=0.12, help="drum inner diameter [m]; default %(default)s")),
        ('--drum-length', dict(type=scenario.positiveFloat, default=0.04, help="drum inner length along its axis [m]; default %(default)s")),
        ('--rpm', dict(type=scenario.positiveFloat, default=30.0, help="rotation speed [rev/min]; default %(default)s")),
        ('--fill', dict(type=fraction, default=0.35, help="fill fraction of the drum volume, in (0, 1); default %(default)s")),
        ('--solid-fraction', dict(type=fraction, default=0.6, help="assumed solid fraction of the bed, sets N from --fill; default %(default)s")),
        ('--revolutions', dict(type=scenario.positiveFloat, default=1.0, help="revolutions measured after the steady state; default %(default)s")),
        ('--max-startup', dict(type=scenario.positiveFloat, default=2.0, help="revolutions allowed to reach the steady state; default %(default)s")),
        (
                '--steady-tolerance',
                dict(
                        type=scenario.positiveFloat,
                        default=1.5,
                        help="steady when consecutive quarter-revolution mean angles differ less [deg]; default %(default)s"
                )
        ),
        ('--samples-per-rev', dict(type=scenario.positiveInt, default=60, help="samples of angle and torque per revolution; default %(default)s")),
        ('--fit-fraction', dict(type=fraction, default=0.6, help="central share of the surface used by the line fit; default %(default)s")),
        ('--ke-threshold', dict(type=scenario.positiveFloat, default=1e-3, help="settled before rotation when Ek / (M g d) is below; default %(default)s")),
]


def parseAndValidate():
	"""Options of the run (scenario.parseOptions plus the drum's); exit with a message on an impossible geometry."""
	options = scenario.parseOptions(__doc__.splitlines()[0], EXTRA_OPTIONS, defaults={'out': 'out/drum', 'particles': None})
	if options.particles is not None:
		sys.exit("drum.py: the number of particles follows from --fill, --drum-diameter and --drum-length; do not give --particles")
	length = 2 * max(options.halfLengths)
	options.particles = particleCount(options)
	froude = angularVelocity(options)**2 * options.drumDiameter / 2 / GRAVITY
	problems = []
	if options.drumDiameter < 5 * length:
		problems.append("the drum diameter %.4g m is less than 5 particle lengths (5 x %.4g m)" % (options.drumDiameter, length))
	if options.drumLength <= 1.1 * length:
		problems.append("the drum length %.4g m does not exceed the particle length %.4g m by 10 %%" % (options.drumLength, length))
	if options.particles < MIN_PARTICLES:
		problems.append(
		        "--fill %g gives only %d particles (at least %d are needed for a free surface)" % (options.fill, options.particles, MIN_PARTICLES)
		)
	if froude >= 1:
		problems.append("Froude number omega^2 R / g = %.3g >= 1: the bed centrifuges and has no free surface; lower --rpm" % froude)
	if problems:
		sys.exit("drum.py: impossible geometry: " + "; ".join(problems))
	return options


def angularVelocity(options):
	"""Drum angular velocity omega [rad/s] from --rpm."""
	return 2 * math.pi * options.rpm / 60.0


def particleCount(options):
	"""N = round(fill phi0 pi R^2 L / V): particles filling `fill` of the drum at solid fraction phi0."""
	radius = options.drumDiameter / 2
	return int(round(options.fill * options.solidFraction * math.pi * radius**2 * options.drumLength / scenario.particleVolume(options)))


def buildDrum(options, material):
	"""Append the closed facet cylinder and return (facet ids, inscribed radius of the mantle [m])."""
	radius = options.drumDiameter / 2
	sides = max(24, int(math.ceil(math.pi * options.drumDiameter / options.diameter)))
	facets = geom.facetCylinder(
	        (0, 0, 0),
	        radius,
	        options.drumLength,
	        orientation=Quaternion((1, 0, 0), math.pi / 2),
	        segmentsNumber=sides,
	        wallMask=7,
	        material=material,
	        color=(0.6, 0.6, 0.6)
	)
	return O.bodies.append(facets), radius * math.cos(math.pi / sides)


def generationBox(inner, bottom, reach):
	"""Largest axis-aligned rectangle [x0, x1] x [z0, z1] [m] inside the circle of radius inner - reach, above z = bottom.

	Scans the top z1 (the box spans its full allowed width at the larger of |z0|, |z1|); returns None if no box
	of positive area exists.
	"""
	limit = inner - reach
	best, box = 0.0, None
	z0 = max(bottom, -limit / math.sqrt(2))
	for z1 in np.linspace(z0, limit, 200)[1:]:
		halfWidth = math.sqrt(max(0.0, limit**2 - max(z0 * z0, z1 * z1)))
		if 2 * halfWidth * (z1 - z0) > best:
			best, box = 2 * halfWidth * (z1 - z0), (-halfWidth, halfWidth, z0, z1)
	return box


def bedTop(ids):
	"""Highest point z [m] of the particles `ids` (centre plus support extent along +z); -inf without particles."""
	return max((O.bodies[i].state.pos[2] + scenario.supportExtent(O.bodies[i], (0, 0, 1)) for i in ids), default=-math.inf)


def fillDrum(options, material, inner, rng, writer):
	"""Generate the particles in batches (module docstring, step 2) and return their ids."""
	ids, volume, reach = [], scenario.particleVolume(options), max(options.halfLengths)
	shapeIndices = (options.shapeIndex, options.shapeIndex) if options.model == 'se' else (2.0, 2.0)
	halfLength = options.drumLength / 2
	while len(ids) < options.particles:
		box = generationBox(inner, bedTop(ids) + 0.01 * options.diameter, reach)
		count = min(options.particles - len(ids), int(GENERATION_FILL * (box[1] - box[0]) * (box[3] - box[2]) * 2 * halfLength / volume)) if box else 0
		full = "drum.py: the drum is full after %d of %d particles; lower --fill or --solid-fraction" % (len(ids), options.particles)
		if count < 1:
			sys.exit(full)
		lower, upper = (box[0], -halfLength, box[2]), (box[1], halfLength, box[3])
		centres, orientations = placeBatch(count, options, shapeIndices, lower, upper, rng, full)
		first = not ids
		ids += [scenario.addParticle(options.model, c, q, options, material) for c, q in zip(centres, orientations)]
		if first:
			O.dt = criticalTimeStep()
		O.run(int(math.sqrt(2 * (box[3] + inner) / GRAVITY) / O.dt) + 1, True)
		writer.progress(len(ids) / options.particles, ids, "filling: %d of %d particles" % (len(ids), options.particles))
	return ids


def placeBatch(count, options, shapeIndices, lower, upper, rng, message):
	"""scenario.randomPlacement of up to `count` particles in the box [lower, upper] [m], halving the count until they
	fit; exit with `message` when not even one does. Return (centres, orientations)."""
	while True:
		try:
			return scenario.randomPlacement(count, options.halfLengths, shapeIndices, lower, upper, rng, gap=0.01 * options.diameter)
		except RuntimeError as error:
			if count == 1:
				sys.exit("%s (%s)" % (message, error))
			count //= 2


def settle(options, ids, writer):
	"""Run the still drum until Ek < keThreshold M g d (checked every 0.02 s, at most 1 s); return the settling time [s]."""
	start, scale = O.time, sum(O.bodies[i].state.mass for i in ids) * GRAVITY * options.diameter
	while scenario.kineticEnergy(ids) > options.keThreshold * scale and O.time - start < 1.0:
		O.run(max(1, int(0.02 / O.dt)), True)
	writer.progress(1.0, ids, "settled in %.3f s, Ek/(M g d) = %.2e" % (O.time - start, scenario.kineticEnergy(ids) / scale))
	return O.time - start


def surfaceAngle(centres, binWidth, fitFraction):
	"""Free-surface angle [deg] from the upper envelope of the centres (module docstring); NaN with < 3 points.
	Positive when the surface rises towards -x, the side the drum lifts when turning about +y (see surfaceLine)."""
	line = surfaceLine(centres, binWidth, fitFraction)
	return math.degrees(math.atan(-line[0])) if line else math.nan


def surfaceLine(centres, binWidth, fitFraction):
	"""(slope, intercept [m], fitted points) of the line z = slope x + intercept fitted to the upper envelope of the
	centres (the highest centre in each bin along x) over the central share of the occupied span; None with < 3 points.

	:param centres: (M, 3) particle centres [m]; :param float binWidth: width of the bins along x [m];
	:param float fitFraction: central share of the occupied span fitted.
	"""
	bins = np.floor(centres[:, 0] / binWidth).astype(int)
	envelope = {}
	for b, x, z in zip(bins, centres[:, 0], centres[:, 2]):
		if b not in envelope or z > envelope[b][1]:
			envelope[b] = (x, z)
	first, last = min(envelope), max(envelope)
	margin = 0.5 * (1.0 - fitFraction) * (last + 1 - first)
	points = np.array([envelope[b] for b in envelope if first + margin <= b + 0.5 <= last + 1 - margin])
	if len(points) < 3:
		return None
	slope, intercept = np.polyfit(points[:, 0], points[:, 1], 1)
	return slope, intercept, points


def drumFigure(path, options, ids, csvPath):
	"""drum-bed.png: the bed in the drum's cross-section (particle outlines seen along the axis, the drum's circle,
	the fitted free surface and the envelope points it was fitted to) beside the surface angle over the revolutions
	(the measuring window shaded)."""
	figure, (bed, history) = figures.newFigure(2)
	figures.drawParticles(bed, ids, axes=(0, 2), towards=-1)
	radius = options.drumDiameter / 2
	around = np.linspace(0, 2 * math.pi, 200)
	bed.plot(radius * np.cos(around), radius * np.sin(around), color='k', linewidth=1.5)
	centres, _ = scenario.centresAndMasses(ids)
	line = surfaceLine(centres, options.diameter, options.fitFraction)
	if line:
		slope, intercept, points = line
		span = np.array([points[:, 0].min(), points[:, 0].max()])
		bed.plot(span, slope * span + intercept, color='C3', linewidth=2, label='fitted surface, %.1f deg' % math.degrees(math.atan(-slope)))
		bed.plot(points[:, 0], points[:, 1], 'o', color='C3', markersize=2.5, label='envelope of the centres')
		bed.legend(loc='upper right', fontsize=8)
	bed.set_xlim(-1.05 * radius, 1.05 * radius)
	bed.set_ylim(-1.05 * radius, 1.05 * radius)
	particle = options.shape if options.polyHalfLengths else '%s, aspect %g' % (options.model, options.aspect)
	bed.set_title('%s, %d particles, %g rpm' % (particle, len(ids), options.rpm), fontsize=10)
	rows = np.genfromtxt(csvPath, delimiter=',', names=True, ndmin=1)
	history.plot(rows['revolutions'], rows['angle'], color='C0', linewidth=1, label='surface angle')
	history.plot(rows['revolutions'], rows['centroidAngle'], color='C1', linewidth=1, label='centroid angle')
	measuring = rows['revolutions'][rows['measuring'] > 0]
	if len(measuring):
		history.axvspan(measuring.min(), measuring.max(), color='0.9', label='measured')
	history.set_xlabel('revolutions [-]')
	history.set_ylabel('angle [deg]')
	history.legend(loc='lower right', fontsize=8)
	return figures.save(figure, path)


def centroidAngle(centroid):
	"""Angle [deg] between the downward vertical and the line from the axis to the bed's centroid (x, z) [m],
	positive when the centroid lies on the -x side (lifted by the rotation about +y)."""
	return math.degrees(math.atan2(-centroid[0], -centroid[1]))


def drivingTorque(facets):
	"""Torque [N m] the motor applies about +y, the sense of rotation, against the particles' forces on the facets in
	the last step: -sum((r - axis) x f + t)_y, the axis through the origin."""
	total = 0.0
	for i in facets:
		position, force, torque = O.bodies[i].state.pos, O.forces.f(i, sync=True), O.forces.t(i, sync=True)
		total += position[2] * force[0] - position[0] * force[2] + torque[1]
	return -total


def sample(options, ids, facets, writer, run):
	"""Measure once and append a drum.csv row; return (surface angle [deg], driving torque [N m], weight torque [N m],
	centroid angle [deg])."""
	centres, masses = scenario.centresAndMasses(ids)
	centroid = masses @ centres[:, [0, 2]] / masses.sum()
	angle = surfaceAngle(centres, options.diameter, options.fitFraction)
	torque = drivingTorque(facets)
	weightTorque = -masses.sum() * GRAVITY * centroid[0]
	tilt = centroidAngle(centroid)
	revolutions = (O.time - run['spinStart']) / run['period']
	writer.series(
	        'drum',
	        t=O.time,
	        revolutions=revolutions,
	        angle=angle,
	        centroidAngle=tilt,
	        torque=torque,
	        torqueFromWeight=weightTorque,
	        measuring=float(run['measureStart'] is not None),
	        kineticEnergy=scenario.kineticEnergy(ids)
	)
	return angle, torque, weightTorque, tilt


def rotate(options, ids, facets, writer):
	"""Spin the drum, find the steady state and measure (module docstring, steps 3-5); return the measured dict."""
	omega = angularVelocity(options)
	rotation = RotationEngine(ids=facets, rotationAxis=(0, 1, 0), angularVelocity=omega, rotateAroundZero=True, zeroPoint=(0, 0, 0), label='drumRotation')
	O.engines = O.engines[:-1] + [rotation, O.engines[-1]]
	period = 2 * math.pi / omega
	run = {
	        'stepsPerSample': max(1, int(round(period / options.samplesPerRev / O.dt))),
	        'window': max(2, options.samplesPerRev // 4),
	        'spinStart': O.time,
	        'measureStart': None,
	        'period': period,
	}
	reference = scenario.startEnergyTracking()
	run['steady'] = spinUp(options, ids, facets, writer, run)
	run['measureStart'] = O.time
	writer.progress(
	        fractionDone(options, run), ids,
	        "steady: %s after %.3f s of rotation; measuring %g revolutions" % (run['steady'], O.time - run['spinStart'], options.revolutions)
	)
	samples = []
	while O.time - run['measureStart'] < options.revolutions * period:
		O.run(run['stepsPerSample'], True)
		samples.append(sample(options, ids, facets, writer, run))
		writer.maybeSnapshot(ids)
		if len(samples) % run['window'] == 0:
			writer.progress(
			        fractionDone(options, run), ids,
			        "measuring: angle %.1f deg, torque %.3g N m" % (np.nanmean(np.array(samples)[:, 0]), np.mean(np.array(samples)[:, 1]))
			)
	return dict(summarize(np.array(samples), run, options, ids), energy=scenario.energyBalance(reference))


def spinUp(options, ids, facets, writer, run):
	"""Rotate until the surface angle is steady (module docstring, step 5) or maxStartup revolutions; return whether steady."""
	angles = []
	while not isSteady(angles, run['window'], options.steadyTolerance):
		if O.time - run['spinStart'] >= options.maxStartup * run['period']:
			return False
		O.run(run['stepsPerSample'], True)
		angles.append(sample(options, ids, facets, writer, run)[0])
		writer.maybeSnapshot(ids)
		if len(angles) % run['window'] == 0:
			writer.progress(
			        fractionDone(options, run), ids, "start-up: %.2f rev, angle %.1f deg (ETA: the start-up limit at most)" %
			        ((O.time - run['spinStart']) / run['period'], np.nanmean(angles[-run['window']:]))
			)
	return True


def fractionDone(options, run):
	"""Share [-] of the simulated time done, of the longest run still possible (start-up limit plus measurement)."""
	if run['measureStart'] is None:
		total = run['spinStart'] + (options.maxStartup + options.revolutions) * run['period']
	else:
		total = run['measureStart'] + options.revolutions * run['period']
	return min(1.0, O.time / total)


def isSteady(angles, window, tolerance):
	"""Whether the means of the last two windows of `window` angle samples [deg] differ by less than tolerance [deg]."""
	if len(angles) < 2 * window:
		return False
	last, previous = np.nanmean(angles[-window:]), np.nanmean(angles[-2 * window:-window])
	return bool(abs(last - previous) < tolerance)


def summarize(samples, run, options, ids):
	"""The measured dict from the measurement samples (rows: angle, torque, weight torque, centroid angle)."""
	angles = samples[:, 0]
	half = len(samples) // 2
	_, masses = scenario.centresAndMasses(ids)
	return {
	        'angleOfRepose': float(np.nanmean(angles)),
	        'angleStd': float(np.nanstd(angles)),
	        'angleHalves': [float(np.nanmean(angles[:half])), float(np.nanmean(angles[half:]))],
	        'angleFromCentroid': float(np.mean(samples[:, 3])),
	        'torque': float(np.mean(samples[:, 1])),
	        'torqueStd': float(np.std(samples[:, 1])),
	        'torqueFromWeight': float(np.mean(samples[:, 2])),
	        'steady': run['steady'],
	        'startupTime': run['measureStart'] - run['spinStart'],
	        'measuredSamples': len(samples),
	        'froude': angularVelocity(options)**2 * options.drumDiameter / 2 / GRAVITY,
	        'bedMass': float(masses.sum()),
	        'timeStep': O.dt,
	}


def main():
	options = parseAndValidate()
	O.reset()
	rng = scenario.seedGenerators(options.seed)
	material = scenario.createMaterial(options)
	facets, inner = buildDrum(options, material)
	O.engines = engines(
	        gravity=(0, 0, -GRAVITY), restitution=options.restitution, rollingFriction=options.rollingFriction, twistingResistance=bool(options.twisting)
	)
	writer = scenario.ResultWriter(options.out, options, vtkEvery=options.vtkEvery)
	print(
	        "drum: %d %s particles, half-lengths %s m, drum %.4g x %.4g m, %g rpm" %
	        (options.particles, options.model, options.halfLengths, options.drumDiameter, options.drumLength, options.rpm),
	        flush=True
	)
	ids = fillDrum(options, material, inner, rng, writer)
	print("drum: dt = %.3g s" % O.dt, flush=True)
	settleTime = settle(options, ids, writer)
	measured = rotate(options, ids, facets, writer)
	measured['settleTime'] = settleTime
	if options.vtkEvery:
		writer.snapshot(ids)
	result = writer.finish(measured, ids)
	drumFigure(os.path.join(options.out, 'drum-bed.png'), options, ids, os.path.join(options.out, 'drum.csv'))
	print("drum result (%s): %d steps, wall time %.1f s (%.3g ms/step)" % (options.out, result['steps'], result['wallTime'], 1e3 * result['timePerStep']))
	for key in ('angleOfRepose', 'angleStd', 'angleHalves', 'angleFromCentroid', 'torque', 'torqueFromWeight', 'steady', 'startupTime', 'froude'):
		print("  %-18s %s" % (key, scenario.formatMeasured(result, key)))


main()
