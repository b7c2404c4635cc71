# -*- coding: utf-8
# Every tool script in scripts/ and scripts/bench/ (the benchmarks) runs on a tiny size and writes what it promises, so
# that a clean-up that breaks one fails the tests (the scenario scripts packing.py, drum.py and hopper.py run in
# checkScenario*): the benchmarks
# (benchmark.py: JSON with the models' figures, and under -j2 with --compare-threads the paired 1- and 2-thread
# figures; bench_contacts.py: JSON with per-contact costs; bench_liggghts.py without LIGGGHTS: JSON with the plugin's
# figures and the LIGGGHTS deck of the same bed; bench_facets.py: JSON with a cone of facets against walls), compare.py on two packing results (table and CSV),
# multisphere_table.py (the shape-error table), study.py (a smoke study through yade-batch: every job writes
# result.json, compare.py --study tabulates them, a rerun finds nothing left to do), bench_study.py on its scenes and
# bench_versions.py timing this build twice from one bed (the same contacts in both).
# Each runs in its own process. (jamming.py runs in checkScenarioJamming, bench_mpi.py in tests/mpi/checkMpiDomains,
# render.py and bench_render.py in tests/gui/checkRenderPixels.) A script that no check runs fails this one.
#   from the repository root: YADE_PREFIX=build/overlay PYTHONPATH=py yade -n -x tests/checks/checkScriptsRun.py
import glob
import json
import os
import sys
import tempfile

from superellipsoid.devtools.testing import check, checkEnergyBalance, checkRefused, loadStrictJson, runLogged, runScenarioJobs, scenarioScript, slowCheck

# The scripts (paths in scripts/) that other checks run.
RUN_ELSEWHERE = {'packing.py', 'drum.py', 'hopper.py', 'jamming.py', 'render.py', 'bench/bench_mpi.py', 'bench/bench_render.py'}


def _allScripts():
	"""The scripts in scripts/ and its sub-folders, as paths relative to it (e.g. 'bench/benchmark.py')."""
	top = os.path.dirname(scenarioScript('packing.py'))
	return {os.path.relpath(path, top) for path in glob.glob(os.path.join(top, '**', '*.py'), recursive=True)}


def _run(command, folder, name):
	"""Run a command in `folder`; its output goes to name.log; raises YadeCheckError when it fails."""
	status, output = runLogged(command, folder, name)
	check(status == 0, "%s failed (exit %s):\n%s" % (name, status, output[-1500:]))
	return output


def _scriptsCheck():
	folder = tempfile.mkdtemp(prefix='checkScriptsRun')
	tiny = {
	        'bench/benchmark.py':
	                ['--sizes', '60', '--models', 'se,ms3,sph', '--settle-time', '0.02', '--pre-time', '0.0005', '--window', '0.0005', '--repeats', '1'],
	        'bench/bench_contacts.py': ['--particles', '40', '--indices', '2', '--steps', '5', '--repeats', '1', '--fresh-repeats', '1'],
	        'bench/bench_liggghts.py': ['--particles', '30', '--settle-time', '0.01', '--pre-steps', '5', '--steps', '20', '--repeats', '1'],
	        'bench/bench_facets.py': ['--particles', '30', '--settle-time', '0.02', '--pre-steps', '5', '--steps', '20', '--repeats', '1'],
	        'liggghts_energy.py': ['--particles', '20', '--collisions', '1', '--drop-time', '0.05'],
	}
	unrun = _allScripts() - set(tiny) - {
	        'compare.py', 'multisphere_table.py', 'study.py', 'bench/bench_study.py', 'bench/bench_versions.py'
	} - RUN_ELSEWHERE
	check(not unrun, "scripts that no check runs: %s" % ', '.join(sorted(unrun)))
	for script, arguments in tiny.items():
		name = os.path.splitext(os.path.basename(script))[0]
		_run(['yade', '-n', '-x', scenarioScript(script)] + arguments + ['--out', name], folder, name)
		written = glob.glob(os.path.join(folder, name, '*.json'))
		check(written, "%s wrote no JSON into %s" % (script, os.path.join(folder, name)))
		with open(written[0]) as handle:
			figures = json.load(handle)
		print("checkScriptsRun: %s wrote %s (%d top-level entries)" % (script, os.path.basename(written[0]), len(figures)))
		check(len(figures) > 0, "%s wrote an empty JSON" % script)
	threads = ['--sizes', '60', '--models', 'se', '--settle-time', '0.02', '--pre-time', '0.0005', '--window', '0.0005', '--repeats', '2']
	_run(['yade', '-j2', '-n', '-x', scenarioScript('bench/benchmark.py'), '--compare-threads'] + threads + ['--out', 'threads'], folder, 'threads')
	with open(os.path.join(folder, 'threads', 'latest.json')) as handle:
		speedups = json.load(handle)['threadSpeedups']
	check(
	        len(speedups) == 1 and speedups[0]['threads'] == 2 and len(speedups[0]['pairedRatios']) == 2 and speedups[0]['speedup'] > 0,
	        "benchmark.py --compare-threads: no paired 1 / 2-thread figures in %r" % speedups
	)
	print("checkScriptsRun: benchmark.py --compare-threads paired 1 and 2 threads (speed-up %.2f on a tiny bed)" % speedups[0]['speedup'])
	with open(os.path.join(folder, 'bench_liggghts', 'in.bed')) as handle:
		deck = handle.read()
	check(deck.count('create_atoms 2 single') == 30 and deck.count('quat_direct') == 30, "bench_liggghts.py: the deck lacks its 30 particles")

	# bench_versions.py: this build under two names, from one bed: the same contacts in both (the bed's state carried over)
	build = os.environ.get('YADE_PREFIX', '') + ':' + os.environ.get('PYTHONPATH', '').split(os.pathsep)[0] if 'YADE_PREFIX' in os.environ else ''
	versions = ['--version', 'a=' + build, '--version', 'b=' + build] if build else ['--version', 'a', '--version', 'b']
	tinyBed = ['--particles', '60', '--pre-steps', '1500', '--warm-steps', '20', '--steps', '20', '--windows', '1', '--rounds', '1']
	_run([sys.executable, scenarioScript('bench/bench_versions.py')] + versions + tinyBed + ['--json', 'versions.json'], folder, 'bench_versions')
	with open(os.path.join(folder, 'versions.json')) as handle:
		summary = json.load(handle)['summary']
	contacts = [row['contacts'] for row in summary.values()]
	check(len(contacts) == 2 and contacts[0] > 0 and contacts[0] == contacts[1], "bench_versions.py: contacts %r from one bed and one build" % contacts)
	print("checkScriptsRun: bench_versions.py timed one build twice from one bed (%d contacts each)" % contacts[0])

	packing = ['--particles', '30', '--max-time', '0.3', '--width', '4']
	runScenarioJobs(
	        scenarioScript('packing.py'), {
	                'se': (packing + ['--out', 'se'], {}),
	                'ms3': (packing + ['--model', 'ms', '--spheres', '3', '--out', 'ms3'], {}),
	                'egg': (packing + ['--shape', 'egg', '--out', 'egg'], {})
	        }, folder
	)
	egg = loadStrictJson(os.path.join(folder, 'egg', 'result.json'))
	check(egg['inputs']['shape'] == 'egg' and len(egg['inputs']['polyHalfLengths']) == 6, "packing.py --shape egg: inputs %r" % egg['inputs'])
	checkEnergyBalance('packing.py --shape egg', egg['measured'])
	checkRefused(scenarioScript('packing.py'), {'msEgg': (['--model', 'ms', '--shape', 'egg'], 'poly-super-ellipsoid')}, folder)
	eggHopper = ['--shape', 'egg', '--particles', '60', '--hopper-width', '0.08', '--orifice', '0.04', '--max-time', '0.6', '--out', 'eggHopper']
	hopper = runScenarioJobs(scenarioScript('hopper.py'), {'eggHopper': (eggHopper, {})}, folder)['eggHopper']['measured']
	check(abs(hopper['massBalance']) < 1e-12 and hopper['dischargedMass'] > 0, "hopper.py --shape egg: %r" % hopper)
	print("checkScriptsRun: packing.py and hopper.py ran with --shape egg (poly-super-ellipsoids; the packing's energy balanced)")
	_run([sys.executable, scenarioScript('compare.py'), 'se', 'ms3', '--out', 'compare'], folder, 'compare')
	for output in ('comparison.md', 'comparison.csv'):
		path = os.path.join(folder, 'compare', output)
		check(os.path.isfile(path) and os.path.getsize(path) > 0, "compare.py did not write %s" % path)
	table = _run([sys.executable, scenarioScript('multisphere_table.py')], folder, 'multisphere_table')
	check(table.count('|') > 20, "multisphere_table.py printed no table:\n%s" % table)
	print("checkScriptsRun: compare.py and multisphere_table.py ran")
	study = [
	        sys.executable,
	        scenarioScript('study.py'), 'packing', '--preset', 'smoke', '--aspects', '2', '--seeds', '1', '2', '--jobs', '2', '--out', 'study'
	]
	_run(study, folder, 'study')
	finished = glob.glob(os.path.join(folder, 'study', 'packing', '*', 'result.json'))
	check(len(finished) == 4, "study.py: %d of the 4 smoke jobs wrote result.json" % len(finished))
	with open(os.path.join(folder, 'study', 'packing', 'compare', 'study.md'), encoding='utf-8') as handle:
		tabulated = handle.read()
	check(
	        '| 2 |' in tabulated and 'ms-3' in tabulated and '(2)' in tabulated,
	        "study.md lacks the aspect-2 rows of se and ms-3 over 2 seeds:\n%s" % tabulated[:800]
	)
	left = _run(study + ['--list'], folder, 'study-list')
	check('ar2-' not in left, "study.py lists finished jobs as pending:\n%s" % left)
	print("checkScriptsRun: study.py ran 4 smoke jobs through yade-batch and resumes with none left")
	_run(['yade', '-n', '-x', scenarioScript('bench/bench_study.py'), 'study', '--tiny', '--json', 'bench_study.json'], folder, 'bench_study')
	with open(os.path.join(folder, 'bench_study.json')) as handle:
		costs = json.load(handle)['results']
	check('ms-3' in costs.get('packing', {}).get('2', {}), "bench_study.py: no cost of ms-3 at aspect 2 in %r" % costs)
	print("checkScriptsRun: bench_study.py timed the smoke study's scenes")


slowCheck('checkScriptsRun', _scriptsCheck)
