"""Helpers for the check scripts (tests/checks/check*.py, run as ``yade -n -x script.py``).

``YadeCheckError`` is the class that YADE's check runner (``yade --check``, scripts/checks-and-tests/checks/
checkList.py) defines in the namespace of the checks, when it exists; otherwise an equivalent class of that name.
"""
import json
import math
import os
import shutil
import subprocess
import sys
import time

import numpy as np

import __main__

YadeCheckError = getattr(__main__, 'YadeCheckError', None)
if YadeCheckError is None:

	class YadeCheckError(Exception):
		"""Raised when a check fails."""


def check(condition, message):
	"""Raise YadeCheckError(message) unless condition is true."""
	if not condition:
		raise YadeCheckError(message)


def inQuickSuite():
	"""True under ``yade --check`` without ``--checkall``: YADE's quick checktest suite, whose checks take seconds."""
	options = getattr(__main__, 'opts', None)
	return bool(getattr(options, 'check', False) and not getattr(options, 'checkall', False))


def slowCheck(name, run):
	"""Run a check that takes minutes (`run()`), except in YADE's quick suite (``yade --check``), which skips it with a
	message as YADE skips its own slow checks there: ctest and ``yade --checkall`` run it."""
	if inQuickSuite():
		print("%s: skipped under yade --check (it takes minutes): ctest and yade --checkall run it" % name)
		return
	run()


def _shippedFile(repositoryFolder, installedFolder, name):
	"""Path of a file of the repository's `repositoryFolder` when the check runs from a checkout (``yade -n -x
	tests/checks/...``), else of its copy installed in the superellipsoid package's `installedFolder` (``yade --check``)."""
	package = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))  # superellipsoid/, this module's parent package
	folders = [os.path.join(package, installedFolder)]
	if sys.argv and sys.argv[0]:  # empty under ``yade --check``, which runs the installed checks
		folders.insert(0, os.path.join(os.path.dirname(os.path.abspath(sys.argv[0])), '..', '..', repositoryFolder))
	for folder in folders:
		path = os.path.normpath(os.path.join(folder, name))
		if os.path.isfile(path):
			return path
	raise YadeCheckError("%s not found (neither in the repository's %s/ nor installed)" % (name, repositoryFolder))


def scenarioScript(name):
	"""Path of a script of scripts/ (e.g. 'packing.py', 'bench/benchmark.py'), in the checkout or installed."""
	return _shippedFile('scripts', 'scripts', name)


def fixturePath(name):
	"""Path of a test fixture (tests/fixtures/NAME), in the checkout or installed."""
	return _shippedFile(os.path.join('tests', 'fixtures'), 'fixtures', name)


def runLogged(command, folder, name, environment=None, timeout=900):
	"""Run a command in `folder` (one OpenMP thread, `environment` added), its output into folder/name.log; return
	(exit status, output)."""
	env = dict(os.environ, OMP_NUM_THREADS='1')
	env.update(environment or {})
	with open(os.path.join(folder, name + '.log'), 'w') as log:
		status = subprocess.call(command, stdout=log, stderr=subprocess.STDOUT, cwd=folder, env=env, timeout=timeout)
	with open(os.path.join(folder, name + '.log'), encoding='utf-8', errors='replace') as log:
		return status, log.read()


def runYadeJson(script, threads, folder, name, timeout=900):
	"""Run `script` (Python source that writes its results as JSON into the file named OUTPUT) in a fresh ``yade -jN``
	process in `folder`, N = `threads`; return the results. Raises YadeCheckError when yade fails or writes nothing."""
	yade = shutil.which('yade') or (sys.argv[0] if os.path.basename(sys.argv[0]).startswith('yade') else None)
	check(yade is not None, "cannot find the yade launcher (shutil.which('yade'))")
	output, path = os.path.join(folder, name + '.json'), os.path.join(folder, name + '.py')
	with open(path, 'w') as f:
		f.write('OUTPUT = %r\n' % output + script)
	status, log = runLogged([yade, '-j%d' % threads, '-n', '-x', path], folder, name, {'OMP_NUM_THREADS': str(threads)}, timeout)
	check(status == 0 and os.path.exists(output), "yade -j%d failed (exit %s):\n%s" % (threads, status, log[-3000:]))
	with open(output) as f:
		return json.load(f)


def poseDeparture(positionsA, orientationsA, positionsB, orientationsB):
	"""Largest differences between two runs' bodies: (max |dx| over position components, max |dq| over quaternion
	components, q and -q being the same rotation)."""
	dx = max(abs(a - b) for p, q in zip(positionsA, positionsB) for a, b in zip(p, q))
	dq = max(min(max(abs(a - b) for a, b in zip(p, q)), max(abs(a + b) for a, b in zip(p, q))) for p, q in zip(orientationsA, orientationsB))
	return dx, dq


def _startScenario(script, arguments, folder, name, environment):
	"""Start `script` under yade (one thread) in `folder`, output to folder/name.log; return (process, log file)."""
	log = open(os.path.join(folder, name + '.log'), 'w')
	process = subprocess.Popen(
	        ['yade', '-n', '-x', script] + arguments,
	        stdout=log,
	        stderr=subprocess.STDOUT,
	        env=dict(os.environ, OMP_NUM_THREADS='1', **environment),
	        cwd=folder
	)
	return process, log


def _finishScenario(process, log, timeout):
	"""Wait for a started scenario; return (exit status, its output)."""
	process.wait(timeout=timeout)
	log.close()
	with open(log.name, encoding='utf-8', errors='replace') as handle:
		return process.returncode, handle.read()


def runScenarioJobs(script, jobs, folder, timeout=900):
	"""Run a scenario script in yade subprocesses (one thread each) from `folder`, two at a time: the next job starts as
	soon as a running one ends, so list the longest first.

	:param jobs: {name: (arguments, extra environment)}; each job must write folder/name/result.json (``--out name``).
	:param timeout: the longest a job may run [s].
	:return: {name: result.json as a dict}, in the order of `jobs`; raises YadeCheckError naming the log of a job that
	   failed or timed out (the other running jobs are then stopped), or if a result.json is not strict JSON (NaN).
	"""
	waiting, running, results = list(jobs), {}, {}
	try:
		while waiting or running:
			while waiting and len(running) < 2:
				name = waiting.pop(0)
				running[name] = _startScenario(script, jobs[name][0], folder, name, jobs[name][1]) + (time.monotonic(),)
			for name, (process, log, started) in list(running.items()):
				if process.poll() is None:
					check(
					        time.monotonic() - started < timeout,
					        "%s %s did not end within %d s, see %s" % (os.path.basename(script), name, timeout, log.name)
					)
					continue
				del running[name]
				log.close()
				check(
				        process.returncode == 0,
				        "%s %s failed (exit %s), see %s" % (os.path.basename(script), name, process.returncode, log.name)
				)
				results[name] = loadStrictJson(os.path.join(folder, name, 'result.json'))
				checkPictures(script, os.path.join(folder, name))
			time.sleep(0.2)
	finally:
		for process, log, _ in running.values():
			process.kill()
			process.wait()
			log.close()
	return {name: results[name] for name in jobs}


FIGURES = {'packing': ['packing-bed.png'], 'drum': ['drum-bed.png'], 'hopper': ['hopper-discharge.png', 'hopper-mass.png'], 'jamming': ['jamming-cell.png']}
"""The figures each scenario script writes beside result.json (besides a plot per CSV series)."""

ENERGY_BALANCE = 0.01
"""Largest change of O.energy.total() over a scenario run, relative to the external work (gravity's, the drum's) [-]:
the issue on energy asks for 1 %; measured 0.1 % for a poured bed of 60 prolate ellipsoids (the leapfrog integrator's
own bookkeeping error, first order in dt)."""


def checkEnergyBalance(name, measured):
	"""Check a scenario's result.json energy balance (scenario.energyBalance): |imbalance| <= ENERGY_BALANCE."""
	energy = measured['energy']
	print("%s: O.energy.total() changed by %.2e of the external work %.3g J" % (name, energy['imbalance'], energy['externalWork']))
	check(energy['externalWork'] > 0, "%s: no external work in the energy balance %r" % (name, energy))
	check(
	        abs(energy['imbalance']) <= ENERGY_BALANCE,
	        "%s: O.energy.total() changed by %.3g of the external work (terms %r)" % (name, energy['imbalance'], energy['terms'])
	)


def checkPictures(script, out):
	"""The run in `out` saved its final scene (a gzip file) and wrote its scenario's figures: PNG images that are not
	blank (more than a handful of distinct colours)."""
	import matplotlib.image
	with open(os.path.join(out, 'scene.yade.gz'), 'rb') as handle:
		check(handle.read(2) == b'\x1f\x8b', "%s/scene.yade.gz is not a gzip file" % out)
	for name in FIGURES.get(os.path.splitext(os.path.basename(script))[0], []):
		path = os.path.join(out, name)
		check(os.path.isfile(path), "%s did not write %s" % (os.path.basename(script), path))
		pixels = matplotlib.image.imread(path)[:, :, :3].reshape(-1, 3)
		colours = len(np.unique(np.round(pixels * 255).astype(int), axis=0))
		check(colours > 20, "%s looks blank: %d distinct colours" % (path, colours))


def loadStrictJson(path):
	"""A JSON file as Python data; YadeCheckError if it holds NaN or Infinity (not JSON: jq and JSON.parse refuse them)."""

	def refuse(constant):
		raise YadeCheckError("%s holds %s, which is not JSON" % (path, constant))

	with open(path) as handle:
		return json.load(handle, parse_constant=refuse)


def checkRefused(script, cases, folder):
	"""Each bad input is refused before any simulation: non-zero exit and a message.

	:param cases: {name: (arguments, text the message must contain)}.
	"""
	label = os.path.splitext(os.path.basename(script))[0]
	for name, (arguments, message) in cases.items():
		status, output = _finishScenario(*_startScenario(script, arguments + ['--out', name], folder, 'bad-' + name, {}), timeout=60)
		print("%s: bad input %-9s -> exit %s" % (label, name, status))
		check(status != 0, "%s %s exited with 0 on bad input" % (label, arguments))
		check(message in output, "%s %s: the message lacks %r:\n%s" % (label, arguments, message, output[-600:]))
		check('step ' not in output, "%s %s simulated before refusing" % (label, arguments))


def withYadeSpheres(engineList, restitution):
	"""`engineList` (from ``engines()``) with YADE's own Hertz-Mindlin for sphere-sphere and sphere-wall contacts
	(Ig2_*_Sphere_ScGeom, Ip2_FrictMat_FrictMat_MindlinPhys with the same restitution, Law2_ScGeom_MindlinPhys_Mindlin):
	an independent reference for the plugin's contact law in the sphere limit."""
	from yade.wrapper import (
	        Ig2_Sphere_Sphere_ScGeom, Ig2_Wall_Sphere_ScGeom, InteractionLoop, Ip2_FrictMat_FrictMat_MindlinPhys, Law2_ScGeom_MindlinPhys_Mindlin,
	        MatchMaker
	)
	loop = next(e for e in engineList if isinstance(e, InteractionLoop))
	ours = [
	        f for f in loop.geomDispatcher.functors
	        if type(f).__name__ not in ('Ig2_Sphere_Sphere_SuperellipsoidGeom', 'Ig2_Wall_Sphere_SuperellipsoidGeom')
	]
	phys = loop.physDispatcher.functors[0]
	match = MatchMaker(algo='val', val=restitution)
	phys.sphereFunctor = Ip2_FrictMat_FrictMat_MindlinPhys(en=match, es=match)
	reference = InteractionLoop(
	        ours + [Ig2_Sphere_Sphere_ScGeom(), Ig2_Wall_Sphere_ScGeom(hertzian=True)], [phys],
	        list(loop.lawDispatcher.functors) + [Law2_ScGeom_MindlinPhys_Mindlin()],
	        label=loop.label
	)
	return [reference if e is loop else e for e in engineList]


def hertzEllipticalRadius(k1, k2):
	"""Force radius R [m] of Hertz's elliptical contact (F = 4/3 E* sqrt(R) depth^1.5) for principal relative
	curvatures k1, k2 [1/m], evaluated independently of the plugin: complete elliptic integrals by the midpoint rule,
	eccentricity by bisection on Johnson's B/A = (E/(1-e^2) - K)/(K - E), then F = (2 pi/3) E* depth a / K(e) with
	a^2 = depth (K - E)/(K e^2 A) (Johnson 1985, 4.2). Relative accuracy ~1e-8."""
	import math
	import numpy as np
	A, B = sorted((0.5 * k1, 0.5 * k2))
	if B / A < 1 + 1e-9:
		return 1 / (2 * A)
	theta = (np.arange(200000) + 0.5) * (0.5 * math.pi / 200000)

	def integrals(e2):
		root = np.sqrt(1 - e2 * np.sin(theta)**2)
		return float(np.sum(1 / root)) * (0.5 * math.pi / 200000), float(np.sum(root)) * (0.5 * math.pi / 200000)

	lo, hi = 0.0, 1.0  # e^2
	for _ in range(60):
		e2 = 0.5 * (lo + hi)
		K, E = integrals(e2)
		(lo, hi) = (e2, hi) if (E / (1 - e2) - K) / (K - E) < B / A else (lo, e2)
	K, E = integrals(0.5 * (lo + hi))
	e2 = 0.5 * (lo + hi)
	a = math.sqrt((K - E) / (K * e2 * A))  # per sqrt(depth)
	return (2 * math.pi / 3 * a / K / (4.0 / 3.0))**2


def uniformRotation(rng):
	"""A uniformly random rotation from a random.Random (Shoemake's subgroup algorithm), as a Quaternion."""
	from yade.minieigenHP import Quaternion
	u1, u2, u3 = rng.random(), rng.random(), rng.random()
	return Quaternion(
	        math.sqrt(u1) * math.cos(2 * math.pi * u3),
	        math.sqrt(1 - u1) * math.sin(2 * math.pi * u2),
	        math.sqrt(1 - u1) * math.cos(2 * math.pi * u2),
	        math.sqrt(u1) * math.sin(2 * math.pi * u3)
	)


def headOnCollision(a, b, sideways, gap, dtFactor=1.0, maxSteps=200000):
	"""Append the bodies `a` and `b` and collide them along x: b starts beyond a where their extents along x leave `gap`
	[m], shifted by `sideways` (Vector3), each body at 1 m/s towards the other; step at `dtFactor` times the scene's
	criticalTimeStep for that impact until they have touched and parted. Returns (their ids, kinetic energy after /
	before - 1), the ratio None when they never touched."""
	from yade import O
	from yade.minieigenHP import Vector3
	from superellipsoid import criticalTimeStep
	from superellipsoid.measures import kineticEnergy, supportExtent
	reach = supportExtent(a, (1, 0, 0)) + supportExtent(b, (-1, 0, 0))
	b.state.pos = a.state.pos + Vector3(reach + gap, 0, 0) + sideways
	ids = O.bodies.append([a, b])
	a.state.vel, b.state.vel = Vector3(1, 0, 0), Vector3(-1, 0, 0)
	O.dt = dtFactor * criticalTimeStep(impactVelocity=2.0)
	before, touched = kineticEnergy(ids), False
	for _ in range(maxSteps):
		O.step()
		contacts = sum(1 for I in O.interactions if I.isReal)
		touched = touched or contacts > 0
		if touched and contacts == 0:
			break
	return ids, (kineticEnergy(ids) / before - 1 if touched else None)


def meshComponents(cells):
	"""The connected piece of each cell (a sequence of point indices) of a mesh, by union-find over shared points: the
	piece's smallest point index, per cell."""
	parent = {}

	def root(v):
		parent.setdefault(v, v)
		while parent[v] != v:
			parent[v] = parent[parent[v]]
			v = parent[v]
		return v

	for cell in cells:
		for v in cell[1:]:
			a, b = root(cell[0]), root(v)
			parent[max(a, b)] = min(a, b)
	return [root(cell[0]) for cell in cells]


def gasParticleShape(kind, rng, radius=0.005):
	"""(half-lengths [m], shape indices) of a particle of the elastic gases of the energy checks: 'spheres' of radius;
	'ellipsoids' of aspect 0.5-3 with that volume-equivalent radius; 'cubes' a = b = c = radius with s1, s2 from 2, 3,
	4, 6; 'mixed' both at once (rng a random.Random)."""
	if kind == 'spheres':
		return (radius, radius, radius), (2, 2)
	indices = (rng.choice((2, 3, 4, 6)), rng.choice((2, 3, 4, 6))) if kind in ('cubes', 'mixed') else (2, 2)
	if kind == 'cubes':
		return (radius, radius, radius), indices
	aspect = rng.uniform(0.5, 3)
	return (radius * aspect**(2 / 3.0), radius / aspect**(1 / 3.0), radius / aspect**(1 / 3.0)), indices
