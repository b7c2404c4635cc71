#!/usr/bin/python3
"""Run the comparative study of You & Zhao (2018) with yade-batch: super-ellipsoids against multi-sphere clumps on the
paper's three tests over aspect ratios and seeds, then tabulate it with compare.py.

    /usr/bin/python3 scripts/study.py [packing hopper drum] [--preset quick|full] [--jobs 2] [--out out/study] [--dry-run]

For each test a yade-batch table of the jobs not yet finished (no ``result.json`` in the job's folder) is written to
``OUT/TEST/pending.table`` and run with ``yade-batch -j JOBS`` (logs ``OUT/TEST/<job>.log``), costliest jobs first so
that the two cores finish together; a rerun skips finished jobs, so an interrupted study resumes where it stopped.
Afterwards ``compare.py OUT/TEST --out OUT/TEST/compare`` writes the tables and figures (also with ``--compare-only``).

Presets (``--list`` prints the jobs with their estimated cost):

* ``quick``: what fits a 2-core machine in a few hours: packing of 400 particles, hopper of 600, drum of the
  default 181 (1 measured revolution); models se, ms3, ms5 at seeds 1-3, ms9 at seed 1 (packing: seeds 1-3);
* ``full``: the sizes of the paper's comparison (packing 2000 particles in a container 12 D wide, hopper 1200, drum
  of the default size with 2 measured revolutions), models se, ms3, ms5, ms9, ms17, seeds 1-3 (many core-days at
  17 spheres; select with ``--models``);
* ``smoke``: a few seconds per job, packing only (the test suite runs the driver with it).

``--aspects``, ``--seeds`` and ``--models`` select a subset of a preset's jobs.

Aspect ratios 0.5, 0.67, 1, 1.5, 2, 3 (< 1 oblate, > 1 prolate); at aspect 1 the models are the sphere as a
super-ellipsoid and the one-sphere clump. The yade program is ``--executable`` (default: ``yade`` on PATH); with a
``--overlay`` install export YADE_PREFIX and PYTHONPATH first (README).
"""
import argparse
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
TESTS = ('packing', 'hopper', 'drum')
ASPECTS = (0.5, 0.67, 1.0, 1.5, 2.0, 3.0)
SEEDS = (1, 2, 3)

RELATIVE_COST = {'se': 1.0, 'ms1': 0.25, 'ms3': 0.5, 'ms5': 1.4, 'ms9': 5.3, 'ms17': 52.0}
"""Cost per simulated second relative to the super-ellipsoid, measured on a flowing bed (docs/performance.md)."""

PRESETS = {
        'quick':
                {
                        'packing': {
                                'options': {
                                        'particles': 400
                                },
                                'seconds': 40,
                                'models': {
                                        'se': SEEDS,
                                        'ms3': SEEDS,
                                        'ms5': SEEDS,
                                        'ms9': SEEDS
                                }
                        },
                        'hopper': {
                                'options': {
                                        'particles': 600
                                },
                                'seconds': 100,
                                'models': {
                                        'se': SEEDS,
                                        'ms3': SEEDS,
                                        'ms5': SEEDS,
                                        'ms9': (1,)
                                }
                        },
                        'drum': {
                                'options': {},
                                'seconds': 160,
                                'models': {
                                        'se': SEEDS,
                                        'ms3': SEEDS,
                                        'ms5': SEEDS,
                                        'ms9': (1,)
                                }
                        },
                },
        'smoke': {
                'packing': {
                        'options': {
                                'particles': 30,
                                'width': 4.0,
                                'maxTime': 0.05
                        },
                        'seconds': 3,
                        'models': {
                                'se': SEEDS,
                                'ms3': SEEDS
                        }
                },
        },
        'full':
                {
                        'packing':
                                {
                                        'options': {
                                                'particles': 2000,
                                                'width': 12.0
                                        },
                                        'seconds': 500,
                                        'models': {m: SEEDS for m in ('se', 'ms3', 'ms5', 'ms9', 'ms17')}
                                },
                        'hopper': {
                                'options': {
                                        'particles': 1200
                                },
                                'seconds': 200,
                                'models': {m: SEEDS for m in ('se', 'ms3', 'ms5', 'ms9', 'ms17')}
                        },
                        'drum': {
                                'options': {
                                        'revolutions': 2.0
                                },
                                'seconds': 300,
                                'models': {m: SEEDS for m in ('se', 'ms3', 'ms5', 'ms9', 'ms17')}
                        },
                },
}
"""Per test: fixed script options (yade-batch columns), the se run's rough wall time [s] and {model: seeds}."""


def jobs(test, preset, onlyModels=None, aspects=ASPECTS, onlySeeds=None):
	"""The study's jobs of one test: a list of dicts (description, table columns, estimated cost [s]), costliest first."""
	setup = PRESETS[preset][test]
	result = []
	for aspect in aspects:
		for model, seeds in setup['models'].items():
			if aspect == 1.0:
				model = {'se': 'se', 'ms3': 'ms1'}.get(model)  # one sphere: se and the one-sphere clump
			if model is None or (onlyModels and model.rstrip('0123456789') not in onlyModels and model not in onlyModels):
				continue
			for seed in (s for s in seeds if not onlySeeds or s in onlySeeds):
				name = 'ar%g-%s-s%d' % (aspect, model, seed)
				columns = {
				        'model': 'ms' if model.startswith('ms') else 'se',
				        'spheres': int(model[2:]) if model.startswith('ms') else 1,
				        'aspect': aspect,
				        'seed': seed
				}
				columns.update(setup['options'])
				result.append({'description': name, 'columns': columns, 'cost': setup['seconds'] * RELATIVE_COST[model]})
	return sorted(result, key=lambda job: -job['cost'])


def folder(out, test, job):
	return os.path.join(out, test, job['description'])


def pending(out, test, allJobs):
	"""The jobs whose folder holds no result.json."""
	return [job for job in allJobs if not os.path.isfile(os.path.join(folder(out, test, job), 'result.json'))]


def writeTable(path, out, test, todo):
	"""A yade-batch table of the jobs (strings quoted: readParamsFromTable evaluates each cell)."""
	names = sorted({name for job in todo for name in job['columns']})
	with open(path, 'w', encoding='utf-8') as table:
		table.write('# written by scripts/study.py: the unfinished jobs of the %s study\n' % test)
		table.write('\t'.join(['description'] + names + ['out']) + '\n')
		for job in todo:
			cells = [job['description']] + [_cell(job['columns'].get(name, '*')) for name in names] + [repr(folder(out, test, job))]
			table.write('\t'.join(cells) + '\n')


def _cell(value):
	return repr(value) if isinstance(value, str) and value != '*' else str(value)


def runBatch(out, test, todo, options):
	"""Run the pending jobs of one test with yade-batch; return its exit status."""
	os.makedirs(os.path.join(out, test), exist_ok=True)
	table = os.path.join(out, test, 'pending.table')
	writeTable(table, out, test, todo)
	command = [
	        options.batch, '-j',
	        str(options.jobs), '--executable', options.executable, '--log',
	        os.path.join(out, test, '@.log'), '--plot-update', '0', table,
	        os.path.join(HERE, test + '.py')
	]
	print(
	        'study: %s: %d jobs, about %.0f min at -j%d: %s' %
	        (test, len(todo), sum(j['cost'] for j in todo) / 60.0 / options.jobs, options.jobs, ' '.join(command)),
	        flush=True
	)
	if options.dryRun:
		return 0
	return subprocess.call(command)


def compare(out, test):
	"""compare.py over the finished jobs of one test."""
	if not any(os.path.isfile(os.path.join(out, test, d, 'result.json')) for d in os.listdir(os.path.join(out, test))):
		print('study: %s: no finished job to compare' % test)
		return 0
	return subprocess.call(
	        [sys.executable,
	         os.path.join(HERE, 'compare.py'),
	         os.path.join(out, test), '--study', '--out',
	         os.path.join(out, test, 'compare')]
	)


def parseOptions(argv):
	parser = argparse.ArgumentParser(description=__doc__.splitlines()[0], formatter_class=argparse.RawDescriptionHelpFormatter)
	parser.add_argument('tests', nargs='*', default=list(TESTS), help='tests to run, in this order (%s); default all' % ', '.join(TESTS))
	parser.add_argument('--preset', choices=sorted(PRESETS), default='quick', help='sizes and models; default %(default)s')
	parser.add_argument('--models', nargs='+', help='only these models (se, ms, ms3, ...)')
	parser.add_argument('--aspects', nargs='+', type=float, default=list(ASPECTS), help='aspect ratios; default %(default)s')
	parser.add_argument('--seeds', nargs='+', type=int, help="only these of the preset's seeds")
	parser.add_argument('--jobs', type=int, default=2, help='simultaneous yade jobs; default %(default)s')
	parser.add_argument('--out', default='out/study', help='results folder; default %(default)s')
	parser.add_argument('--executable', default='yade', help='the yade program of the jobs; default %(default)s')
	parser.add_argument('--batch', default='yade-batch', help='the yade-batch program; default %(default)s')
	parser.add_argument('--dry-run', dest='dryRun', action='store_true', help='write the tables and print the commands only')
	parser.add_argument('--list', action='store_true', help='print the pending jobs and their estimated cost, then stop')
	parser.add_argument('--compare-only', dest='compareOnly', action='store_true', help='only tabulate the finished jobs')
	options = parser.parse_args(argv)
	unknown = [test for test in options.tests if test not in TESTS]
	if unknown:
		parser.error('unknown test %s; choose from %s' % (', '.join(unknown), ', '.join(TESTS)))
	missing = [test for test in options.tests if test not in PRESETS[options.preset]]
	if missing:
		parser.error('preset %s has no %s study' % (options.preset, ', '.join(missing)))
	if options.jobs < 1:
		parser.error('--jobs must be >= 1, got %d' % options.jobs)
	for program in (options.executable, options.batch):
		if not options.compareOnly and not options.list and shutil.which(program) is None:
			parser.error('%s not found (install yade, or name it with --executable/--batch)' % program)
	return options


def main(argv=None):
	options = parseOptions(sys.argv[1:] if argv is None else argv)
	status = 0
	for test in options.tests:
		todo = pending(options.out, test, jobs(test, options.preset, options.models, options.aspects, options.seeds))
		if options.list:
			for job in todo:
				print('%-8s %-18s ~%5.0f s  %s' % (test, job['description'], job['cost'], job['columns']))
			continue
		if todo and not options.compareOnly:
			status = runBatch(options.out, test, todo, options) or status
		if not options.dryRun and os.path.isdir(os.path.join(options.out, test)):
			status = compare(options.out, test) or status
	return status


if __name__ == '__main__':
	sys.exit(main())
