# -*- coding: utf-8
# The plugin's scenes under YADE's MPI domain decomposition (yade.mpy), 3 ranks on this machine (mpiexec
# --oversubscribe; the master keeps the wall and the facet box, two workers the particles split at x = 0.1 m):
#  * facets: super-ellipsoids and spheres falling into a facet box on a wall floor (contacts from the first step,
#    across the subdomain boundary and the box's coplanar facet diagonals): after 600 steps every particle is where
#    the serial run puts it, within 1e-9 m (measured: 0, the same arithmetic in the same order);
#  * realloc: the same with mpy.REALLOCATE_FREQUENCY = 2 (bodies move between subdomains): no particle and no mass
#    lost (masses equal to the serial run's to 1e-12 relative), positions within 1e-9 m of the serial run;
#  * poly: the realloc scene with poly-super-ellipsoid grains (six half-lengths, a principal frame rotated from the
#    shape's) in place of the super-ellipsoids, sent between subdomains as they move: positions within 1e-9 m, no mass lost;
#  * clumps: 5-sphere clumps run to the end and keep every clump and its mass, and end within 1e-5 m (0.2 % of the
#    smallest half-length) of the serial run: measured 7.4e-8 m. They are not bit-equal because mpy sends another
#    subdomain's clump members without their clump, and a contact with such a mirror is damped with the member's mass
#    (before, the law dereferenced the missing clump and the worker crashed; and mpy's merge aborted on a clump
#    without a material, which multisphere() now gives it).
#  * scripts/bench/bench_mpi.py runs on a tiny bed on one process and on 3 ranks and writes its figures.
# Fails with a clear message when mpiexec or mpi4py is missing (never skips).
#   YADE_PREFIX=build/overlay PYTHONPATH=py python3 tests/mpi/checkMpiDomains.py
import json
import os
import shutil
import sys
import tempfile

import numpy as np

from superellipsoid.devtools.testing import runLogged, scenarioScript

HERE = os.path.dirname(os.path.abspath(__file__))
SCENE = os.path.join(HERE, 'mpiScene.py')
TOLERANCE = 1e-9  # m
CLUMP_TOLERANCE = 1e-5  # m


def fail(message):
	sys.exit("checkMpiDomains: FAILED: " + message)


def run(command, folder, name):
	status, output = runLogged(command, folder, name, timeout=600)
	if status != 0:
		fail("%s failed (exit %s):\n%s" % (' '.join(command), status, output[-3000:]))
	return output


def onThreeRanks(command):
	"""`command` under mpiexec on 3 ranks of this machine, with this build's environment."""
	mpiexec = shutil.which('mpiexec')
	if not mpiexec:
		fail("mpiexec not found (Debian package openmpi-bin; ./setup.sh installs it)")
	prefix = [mpiexec, '--allow-run-as-root', '--oversubscribe', '-np', '3']
	for name in ('YADE_PREFIX', 'PYTHONPATH', 'HOME'):
		if name in os.environ:
			prefix += ['-x', name]
	return prefix + command


def benchmarkRuns(folder):
	"""scripts/bench/bench_mpi.py on a tiny bed, on one process and on 3 ranks: both write their figures (JSON) for the same
	bed with contacts, and the second prints the speed-up."""
	script = scenarioScript('bench/bench_mpi.py')
	command = ['yade', '-j1', '-n', '-x', script, '--particles', '300', '--steps', '20', '--out', os.path.join(folder, 'bench')]
	run(command, folder, 'bench-serial')
	output = run(onThreeRanks(command), folder, 'bench-mpi')
	figures = []
	for ranks in (1, 3):
		path = os.path.join(folder, 'bench', 'bench-mpi-%d.json' % ranks)
		if not os.path.isfile(path):
			fail("bench_mpi.py wrote no %s" % path)
		with open(path) as handle:
			figures.append(json.load(handle))
	if not all(f['particles'] == 300 and f['realContacts'] > 0 and f['timePerStep'] > 0 for f in figures):
		fail("bench_mpi.py figures are incomplete: %s" % figures)
	if 'speed-up' not in output:
		fail("bench_mpi.py on 3 ranks printed no speed-up:\n%s" % output[-1500:])
	print("checkMpiDomains: bench_mpi.py ran on 1 and 3 ranks (%d and %d real contacts)" % (figures[0]['realContacts'], figures[1]['realContacts']))


def positions(folder, case, mode):
	"""{id: (x, y, z, mass)} written by mpiScene.py in `mode` for `case`."""
	path = os.path.join(folder, '%s-%s.txt' % (case, mode))
	command = ['yade', '-n', '-x', SCENE, mode, case, path]
	if mode == 'mpi':
		command = onThreeRanks(command)
	output = run(command, folder, '%s-%s' % (case, mode))
	if not os.path.isfile(path):
		fail("%s %s wrote no %s:\n%s" % (case, mode, path, output[-2000:]))
	rows = np.loadtxt(path, ndmin=2)
	print("checkMpiDomains: %-7s %-6s %s" % (case, mode, [line for line in output.splitlines() if line.startswith('mpiScene:')][-1]))
	return {int(r[0]): r[1:] for r in rows}


def compare(case, serial, parallel, tolerance):
	if sorted(serial) != sorted(parallel):
		fail("%s: particles %s missing after the MPI run" % (case, sorted(set(serial) - set(parallel))))
	moved = max(np.abs(serial[i][:3] - parallel[i][:3]).max() for i in serial)
	massError = max(abs(parallel[i][3] / serial[i][3] - 1) for i in serial)
	print("checkMpiDomains: %-7s largest position difference %.3g m, mass difference %.3g" % (case, moved, massError))
	if massError > 1e-12:
		fail("%s: particle masses differ from the serial run by %.3g (relative)" % (case, massError))
	if moved > tolerance:
		fail("%s: a particle ends %.3g m from where the serial run puts it (tolerance %g m)" % (case, moved, tolerance))


def main():
	try:
		import mpi4py  # noqa: F401  (mpy needs it)
	except ImportError:
		fail("mpi4py is missing (Debian package python3-mpi4py; ./setup.sh installs it)")
	folder = tempfile.mkdtemp(prefix='checkMpiDomains')
	for case, tolerance in (('facets', TOLERANCE), ('realloc', TOLERANCE), ('poly', TOLERANCE), ('clumps', CLUMP_TOLERANCE)):
		compare(case, positions(folder, case, 'serial'), positions(folder, case, 'mpi'), tolerance)
	print("checkMpiDomains: yade.mpy runs match the serial runs")
	benchmarkRuns(folder)
	shutil.rmtree(folder)


if __name__ == '__main__':
	main()
