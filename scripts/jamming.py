# -*- coding: utf-8
"""Jammed packing of frictionless particles compressed isotropically in a periodic cell (Donev et al. 2004).

Run (options after the script name; --help lists them):

    yade -n -x scripts/jamming.py [--model se|ms] [--aspect 1.5] [--particles 400] [--out out/jamming] ...

or under yade-batch with scripts/tables/jamming.table (columns named like the options' attributes).

Protocol
--------
1. Cell: a cube, periodic on all three axes, whose volume makes the particles fill ``initialFill`` of it.
2. Generation: ``particles`` identical particles at random non-overlapping positions and uniformly random
   orientations inside the cell (scenario.randomPlacement; the cell grows by 25 % steps until they fit), at rest.
3. Compression: frictionless (``--friction 0`` by default) Hertz contacts with restitution 0.5, YADE's numerical
   damping ``damping`` on the fluctuating velocities (the cell's affine motion is not damped). Every
   ``servoEvery`` steps the mean pressure p = -tr(sigma)/3 from the contacts (utils.getStress) sets the isotropic
   strain rate (periodic.servoStrainRate): the full rate while loose, proportional to 1 - p / p_target near the
   target, expansion above it. The full rate is ``inertialNumber`` I / (D sqrt(rho / p_target)), D the
   volume-equivalent diameter: I compares the compression time with the time a particle needs to rearrange under
   the target pressure; the packing is quasi-static for I << 1, and jammed packings get denser as I falls. Below
   1 % of the target pressure (the gas, and a loose network) the rate is that of ``gasInertialNumber``: the gas
   has nothing to relax, and the switch is instant (YADE changes the affine velocities with the rate).
   p_target = ``pressureRatio`` E* with E* = E / (2 (1 - nu^2)): overlaps are of order (p/E*)^(2/3) D, so
   1e-4 keeps them near 0.2 % of D (the hard-particle limit of Donev et al. within ~0.002 in packing fraction).
4. Jammed: once p is within ``pressureTolerance`` of p_target and YADE's unbalanced force is below
   ``unbalancedThreshold``; the run also stops at ``maxTime`` (``jammed`` false).
5. Measures (result.json, ``measured``): ``packingFraction`` (total particle volume / cell volume, rattlers
   included); ``coordinationNumber`` (all particles) and ``coordinationNumberNoRattlers`` with ``rattlerFraction``
   (rattlers: fewer than ``minContacts`` force-bearing contacts, removed sweep by sweep, periodic.withoutRattlers);
   ``pressure`` [Pa], ``pressureRatio`` p/E*; ``nematicOrder`` (0 isotropic); ``jammed``, ``jamTime`` [s],
   ``unbalancedForce``, ``strainRate`` [1/s], ``timeStep`` [s].
   Time series ``compression.csv``: packing fraction, pressure ratio, coordination number, strain rate, unbalanced force.
"""
import math
import os

import numpy as np

from yade import O, PyRunner

from superellipsoid import criticalTimeStep, engines
from superellipsoid import figures, periodic, scenario

EXTRA_OPTIONS = [
        ('--pressure-ratio', dict(type=scenario.positiveFloat, default=1e-4, help="target pressure / E*; default %(default)s")),
        ('--inertial-number', dict(type=scenario.positiveFloat, default=1e-3, help="full compression rate as an inertial number; default %(default)s")),
        ('--gas-inertial-number', dict(type=scenario.positiveFloat, default=2e-2, help="the same below 1 %% of the target pressure; default %(default)s")),
        ('--initial-fill', dict(type=scenario.positiveFloat, default=0.2, help="packing fraction of the generated gas; default %(default)s")),
        ('--damping', dict(type=scenario.dampingValue, default=0.2, help="NewtonIntegrator numerical damping in [0, 1); default %(default)s")),
        ('--pressure-tolerance', dict(type=scenario.positiveFloat, default=0.02, help="jammed when |p / p_target - 1| is below; default %(default)s")),
        ('--unbalanced-threshold', dict(type=scenario.positiveFloat, default=1e-3, help="jammed when the unbalanced force is below; default %(default)s")),
        ('--min-contacts', dict(type=scenario.positiveInt, default=4, help="fewer force-bearing contacts make a rattler; default %(default)s")),
        ('--max-time', dict(type=scenario.positiveFloat, default=60.0, help="simulated time limit [s]; default %(default)s")),
        ('--servo-every', dict(type=scenario.positiveInt, default=10, help="steps between servo updates; default %(default)s")),
        ('--check-every', dict(type=scenario.positiveInt, default=1000, help="steps between checks, time-series rows and progress lines; default %(default)s")),
]


def targetPressure(options):
	"""p_target [Pa] = pressureRatio E*, E* = E / (2 (1 - nu^2)) the contact modulus of two identical particles."""
	return options.pressureRatio * options.young / (2 * (1 - options.poisson**2))


def buildScene(options, rng):
	"""Create the periodic cell, the particles and the engines; return the particle ids."""
	O.reset()
	O.periodic = True
	material = scenario.createMaterial(options)
	side = (options.particles * scenario.particleVolume(options) / options.initialFill)**(1 / 3)
	for attempt in range(10):
		try:
			centres, orientations = scenario.randomPlacement(
			        options.particles, options.halfLengths, (options.shapeIndex, options.shapeIndex), (0, 0, 0), (side, side, side), rng
			)
			break
		except RuntimeError:
			if attempt == 9:
				raise
			side *= 1.25**(1 / 3)
	O.cell.hSize = np.diag([side] * 3).tolist()
	ids = [scenario.addParticle(options.model, centre, orientation, options, material) for centre, orientation in zip(centres, orientations)]
	O.engines = engines(
	        gravity=(0, 0, 0),
	        damping=options.damping,
	        restitution=options.restitution,
	        rollingFriction=options.rollingFriction,
	        twistingResistance=bool(options.twisting)
	)
	O.dt = criticalTimeStep()
	return ids


def strainRateOf(options, inertialNumber):
	"""Strain rate [1/s] of an inertial number I at the target pressure: I / (D sqrt(rho / p_target))."""
	return inertialNumber / (options.diameter * math.sqrt(options.density / targetPressure(options)))


def servo(options):
	"""The servo's PyRunner (module docstring, step 3): every servoEvery steps, the strain rate from the pressure."""
	global servoStep
	target, maxRate, gasRate = targetPressure(options), strainRateOf(options, options.inertialNumber), strainRateOf(options, options.gasInertialNumber)
	servoStep = lambda: periodic.applyIsotropicStrainRate(periodic.servoStrainRate(periodic.meanPressure(), target, maxRate, gasRate))
	return PyRunner(iterPeriod=options.servoEvery, initRun=True, command='servoStep()', label='servo')


def compress(options, ids, writer):
	"""Servo-controlled compression until jammed (module docstring) or maxTime; return (jammed, pressure, unbalanced)."""
	target = targetPressure(options)
	volume = scenario.particleVolume(options)
	O.engines = O.engines[:-1] + [servo(options)] + O.engines[-1:]
	while True:
		O.run(options.checkEvery, True)
		pressure, unbalanced = periodic.meanPressure(), scenario.unbalancedForce()
		fraction = periodic.packingFraction([volume] * len(ids))
		writer.series(
		        'compression',
		        t=O.time,
		        packingFraction=fraction,
		        pressureRatio=pressure / target * options.pressureRatio,
		        coordination=scenario.coordinationNumber(ids),
		        strainRate=O.cell.velGrad[0, 0],
		        unbalancedForce=unbalanced if math.isfinite(unbalanced) else 1.0
		)
		jammed = abs(pressure / target - 1) < options.pressureTolerance and unbalanced < options.unbalancedThreshold
		if jammed or O.time >= options.maxTime:
			O.engines = [e for e in O.engines if e.label != 'servo']
			periodic.applyIsotropicStrainRate(0.0)
			return jammed, pressure, unbalanced
		writer.progress(O.time / options.maxTime, ids, "phi = %.4f  p/p_target = %.3f  unbalanced = %.2e" % (fraction, pressure / target, unbalanced))


def measure(options, ids, pressure):
	"""The measured quantities of the jammed packing (module docstring, step 5), as a dict."""
	noRattlers, rattlerFraction = periodic.coordinationWithoutRattlers(ids, options.minContacts)
	result = {
	        'packingFraction': periodic.packingFraction([scenario.particleVolume(options)] * len(ids)),
	        'coordinationNumber': scenario.coordinationNumber(ids),
	        'coordinationNumberNoRattlers': noRattlers if math.isfinite(noRattlers) else scenario.Undefined("every particle is a rattler"),
	        'rattlerFraction': rattlerFraction,
	        'pressure': pressure,
	        'pressureRatio': pressure / targetPressure(options) * options.pressureRatio,
	        'cellSize': O.cell.size[0],
	        'timeStep': O.dt,
	}
	if options.model == 'ms':
		result['solidFraction'] = periodic.packingFraction([scenario.particleVolume(options, solid=True)] * len(ids))
	if options.aspect != 1:
		result['nematicOrder'] = scenario.orderParameters([scenario.particleAxis(O.bodies[i]) for i in ids])['nematicOrder']
	return result


def cellFigure(path, options, ids, measured):
	"""jamming-cell.png: the particles of the jammed cell seen along z, with the cell's outline."""
	figure, (view,) = figures.newFigure(1)
	figures.drawParticles(view, ids, axes=(0, 1))
	side = O.cell.size[0]
	view.plot([0, side, side, 0, 0], [0, 0, side, side, 0], color='k', linewidth=1)
	view.set_title(
	        '%s, aspect %g: phi = %.3f, Z = %.2f without rattlers' %
	        (options.model, options.aspect, measured['packingFraction'], measured.get('coordinationNumberNoRattlers') or float('nan')),
	        fontsize=10
	)
	return figures.save(figure, path)


def main():
	options = scenario.parseOptions(__doc__.splitlines()[0], EXTRA_OPTIONS, defaults={'out': 'out/jamming', 'particles': 200, 'friction': 0.0})
	ids = buildScene(options, scenario.seedGenerators(options.seed))
	writer = scenario.ResultWriter(options.out, options, vtkEvery=options.vtkEvery)
	print(
	        "jamming: %d %s particles, half-lengths %s m, cell %.4g m, target p = %.4g Pa, full strain rate %.3g 1/s, dt = %.3g s" %
	        (len(ids), options.model, options.halfLengths, O.cell.size[0], targetPressure(options), strainRateOf(options, options.inertialNumber), O.dt),
	        flush=True
	)
	jammed, pressure, unbalanced = compress(options, ids, writer)
	measured = measure(options, ids, pressure)
	measured.update(jammed=jammed, jamTime=O.time, unbalancedForce=unbalanced)
	if options.vtkEvery:
		writer.snapshot(ids)
	result = writer.finish(measured, ids)
	cellFigure(os.path.join(options.out, 'jamming-cell.png'), options, ids, measured)
	print(
	        "jamming result (%s): jammed %s at t = %.3f s after %d steps, wall time %.1f s (%.3g ms/step)" %
	        (options.out, jammed, O.time, result['steps'], result['wallTime'], 1e3 * result['timePerStep'])
	)
	for key in (
	        'packingFraction', 'solidFraction', 'coordinationNumber', 'coordinationNumberNoRattlers', 'rattlerFraction', 'pressureRatio', 'nematicOrder'
	):
		if key in measured:
			print("  %-30s %s" % (key, scenario.formatMeasured(result, key)))


main()
