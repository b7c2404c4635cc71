# -*- coding: utf-8
# compare.py --study --costs: the accuracy-against-cost table of study.md and its take-away sentences, on synthetic
# result.json files (three tests, four aspect ratios, se and clumps of 1-9 spheres, seeds 1-3; the hopper's 9-sphere
# clumps at one seed) and a synthetic cost JSON of bench_study.py's layout with known ratios. Every number of the table
# (deviation in % and in pooled seed scatter, cost ratio and range), the fewest spheres of each sentence and the seed
# scatter at aspect 2 (whether it resolves 1 %) are computed here independently from the synthetic values; the drum has
# no costs, so its cells say '-' and it gets no figure, while the packing and hopper figures are written when matplotlib
# is there.
#   from the repository root: PYTHONPATH=py yade -n -x tests/checks/checkStudyAccuracy.py
import json
import math
import os
import re
import sys
import tempfile

from superellipsoid.devtools.testing import check, runLogged, scenarioScript

ASPECTS = (0.67, 1.0, 2.0, 3.0)
SEEDS = (1, 2, 3)
TOLERANCE = 1.0  # per cent, compare.py's TOLERANCE_PERCENT
# test: (main quantity, se value, seed offsets, {aspect: {spheres: deviation from se in %}}, {spheres: seeds})
TESTS = {
        'packing':
                (
                        'packingFractionCentral', 0.6, (-0.003, 0.0, 0.003), {
                                0.67: {
                                        3: 30.0,
                                        5: 8.0,
                                        9: 0.9
                                },
                                1.0: {
                                        1: 0.2
                                },
                                2.0: {
                                        3: 25.0,
                                        5: 0.4,
                                        9: 0.8
                                },
                                3.0: {
                                        3: 40.0,
                                        5: 3.0,
                                        9: -0.7
                                }
                        }, {}
                ),
        'hopper':
                (
                        'dischargeRate', 0.8, (-0.04, 0.0, 0.04), {
                                0.67: {
                                        3: 6.0,
                                        5: -4.0,
                                        9: -1.5
                                },
                                1.0: {
                                        1: 0.5
                                },
                                2.0: {
                                        3: -3.0,
                                        5: -2.0,
                                        9: -1.2
                                },
                                3.0: {
                                        3: 9.0,
                                        5: 2.5,
                                        9: 1.1
                                }
                        }, {
                                9: (1,)
                        }
                ),
        'drum': ('angleOfRepose', 42.0, (-0.3, 0.0, 0.3), {
                0.67: {
                        3: 4.0,
                        9: 0.5
                },
                1.0: {
                        1: -1.5
                },
                2.0: {
                        3: 5.0,
                        9: 0.7
                },
                3.0: {
                        3: 0.2,
                        9: -2.0
                }
        }, {}),
}
BASE_COST = {1: 0.3, 3: 0.5, 5: 1.4, 9: 5.0}


def costRatio(spheres, aspect):
	"""The synthetic cost ratio of a clump model to se, and its paired windows' range."""
	ratio = BASE_COST[spheres] * (1 + 0.1 * aspect)
	return ratio, [0.95 * ratio, 1.08 * ratio]


def writeRun(folder, test, quantity, aspect, spheres, seed, value):
	"""A result.json as ResultWriter writes it (the fields compare.py --study reads)."""
	model = 'se' if spheres is None else 'ms%d' % spheres
	path = os.path.join(folder, test, 'ar%g-%s-s%d' % (aspect, model, seed))
	os.makedirs(path)
	run = {
	        'scenario': test,
	        'inputs':
	                {
	                        'aspect': aspect,
	                        'model': 'se' if spheres is None else 'ms',
	                        'spheres': 1 if spheres is None else spheres,
	                        'seed': seed,
	                        'out': path
	                },
	        'measured': {
	                quantity: value,
	                'timeStep': 1e-5
	        },
	        'particles': 100,
	        'steps': 1000,
	        'wallTime': 10.0,
	        'timePerStep': 0.01
	}
	with open(os.path.join(path, 'result.json'), 'w') as handle:
		json.dump(run, handle)


def meanSd(values):
	mean = sum(values) / len(values)
	return mean, (math.sqrt(sum((v - mean)**2 for v in values) / (len(values) - 1)) if len(values) > 1 else None)


def expectedRows(test):
	"""{(aspect, spheres): (deviation %, deviation in pooled scatter, cost ratio or None, range or None, pooled scatter
	in % of se)}, computed from the synthetic values written for `test`."""
	quantity, se, offsets, deviations, seedsOf = TESTS[test]
	seMean, seSd = meanSd([se + o for o in offsets])
	rows = {}
	for aspect, models in deviations.items():
		for spheres, deviation in models.items():
			seeds = seedsOf.get(spheres, SEEDS)
			values = [se * (1 + deviation / 100) + offsets[s - 1] for s in seeds]
			mean, sd = meanSd(values)
			known = [x for x in (seSd, sd) if x is not None]
			scatter = math.sqrt(sum(x * x for x in known) / len(known))
			cost = costRatio(spheres, aspect) if test != 'drum' else (None, None)
			difference = mean - seMean
			rows[(aspect, spheres)] = (100 * difference / abs(seMean), difference / scatter, cost[0], cost[1], 100 * scatter / abs(seMean))
	return rows


def fewest(rows, aspects, column, limit):
	"""The fewest spheres within `limit` (column 0: %, 1: scatter) at every one of `aspects`, or None."""
	candidates = sorted({n for (_, n) in rows})
	for n in candidates:
		if all((a, n) in rows and abs(rows[(a, n)][column]) <= limit for a in aspects):
			return n
	return None


def section(text, test):
	"""The lines of study.md's accuracy section for one test: its table rows and its sentences."""
	start = text.index('### %s: ' % test)
	end = text.find('### ', start + 4)
	return text[start:end if end >= 0 else len(text)]


def parseTable(block):
	"""{(aspect, model): cell} of one test's accuracy table."""
	lines = [line for line in block.splitlines() if line.startswith('|')]
	header = [c.strip() for c in lines[0].strip('|').split('|')]
	cells = {}
	for line in lines[2:]:
		row = [c.strip() for c in line.strip('|').split('|')]
		for name, cell in zip(header[2:], row[2:]):
			cells[(float(row[0]), name)] = cell
	return cells


CELL = re.compile(r'^([+-]\d+\.\d+) % \[([+-]\d+\.\d+)\], (\S+)x(?: \((\S+)-(\S+)\))?$')


def checkStudyAccuracy():
	folder = tempfile.mkdtemp(prefix='checkStudyAccuracy')
	for test, (quantity, se, offsets, deviations, seedsOf) in TESTS.items():
		for aspect, models in deviations.items():
			for seed in SEEDS:
				writeRun(folder, test, quantity, aspect, None, seed, se + offsets[seed - 1])
			for spheres, deviation in models.items():
				for seed in seedsOf.get(spheres, SEEDS):
					writeRun(folder, test, quantity, aspect, spheres, seed, se * (1 + deviation / 100) + offsets[seed - 1])
	costs = {'results': {}}
	for test in ('packing', 'hopper'):
		for aspect, models in TESTS[test][3].items():
			entry = costs['results'].setdefault(test, {}).setdefault('%g' % aspect, {'se': {'ratioToSe': 1.0, 'ratioToSeRange': [1.0, 1.0]}})
			for spheres in models:
				ratio, spread = costRatio(spheres, aspect)
				entry['ms-%d' % spheres] = {'ratioToSe': ratio, 'ratioToSeRange': spread}
	with open(os.path.join(folder, 'costs.json'), 'w') as handle:
		json.dump(costs, handle)
	status, output = runLogged(
	        [
	                sys.executable,
	                scenarioScript('compare.py'),
	                os.path.join(folder, 'packing'),
	                os.path.join(folder, 'hopper'),
	                os.path.join(folder, 'drum'), '--study', '--costs',
	                os.path.join(folder, 'costs.json'), '--out',
	                os.path.join(folder, 'compare')
	        ], folder, 'compare'
	)
	check(status == 0, "compare.py --study --costs failed (exit %s):\n%s" % (status, output[-2000:]))
	with open(os.path.join(folder, 'compare', 'study.md'), encoding='utf-8') as handle:
		text = handle.read()
	check('## Accuracy against cost' in text, "study.md has no accuracy section:\n%s" % text[-1500:])
	accuracy = text[text.index('## Accuracy against cost'):]
	compared = 0
	for test in TESTS:
		block = section(accuracy, test)
		check(block.startswith('### %s: %s' % (test, TESTS[test][0])), "the %s section names no %s:\n%s" % (test, TESTS[test][0], block[:300]))
		cells = parseTable(block)
		expected = expectedRows(test)
		for (aspect, spheres), (percent, scatter, ratio, spread, _) in expected.items():
			cell = cells.get((aspect, 'ms-%d' % spheres))
			match = CELL.match(cell or '')
			check(match is not None, "%s aspect %g ms-%d: cell %r is not 'dev %% [scatter], ratio x (range)'" % (test, aspect, spheres, cell))
			check(
			        abs(float(match.group(1)) - percent) <= 0.006,
			        "%s aspect %g ms-%d: deviation %s %%, expected %.3f" % (test, aspect, spheres, match.group(1), percent)
			)
			check(
			        abs(float(match.group(2)) - scatter) <= 0.006,
			        "%s aspect %g ms-%d: %s scatter units, expected %.3f" % (test, aspect, spheres, match.group(2), scatter)
			)
			if ratio is None:
				check(match.group(3) == '-' and match.group(4) is None, "%s has no costs, yet its cell says %r" % (test, cell))
			else:
				shown = [float(match.group(k)) for k in (3, 4, 5)]
				check(
				        all(abs(a / b - 1) < 5e-3 for a, b in zip(shown, [ratio] + spread)),
				        "%s aspect %g ms-%d: cost %s, expected %.3g (%.3g-%.3g)" % (test, aspect, spheres, cell, ratio, spread[0], spread[1])
				)
			compared += 1
		extra = {k: v for k, v in cells.items() if (k[0], int(k[1].split('-')[1])) not in expected and v != '-'}
		check(not extra, "%s: cells for models not run: %r" % (test, extra))
		sentences = [line[2:] for line in block.splitlines() if line.startswith('- ')]
		check(
		        len(sentences) == 4 and sentences[3].startswith('You & Zhao (2018)'),
		        "%s: not two take-aways, the seed scatter and the paper's conclusion:\n%s" % (test, block)
		)
		scatters = [expected[k][4] for k in expected if k[0] == 2.0]
		low, high = '%.2g' % min(scatters), '%.2g' % max(scatters)
		resolution = "The pooled seed sd at aspect 2 is %s %% of the super-ellipsoid's" % (low if low == high else low + '-' + high)
		resolution += ", more than the 1 % asked" if min(scatters) > TOLERANCE else "."
		check(sentences[1].startswith(resolution), "%s: the seed-scatter sentence is not %r:\n%s" % (test, resolution, sentences[1]))
		for column, criterion, unit in ((0, '1 % of the super-ellipsoid', '%'), (1, '1 pooled seed sd of the super-ellipsoid', 'sd')):
			limit = TOLERANCE if column == 0 else 1.0
			n = fewest(expected, [2.0], column, limit)
			if n is None:
				spheres = max(s for (a, s) in expected if a == 2.0)
				closest = min((s for (a, s) in expected if a == 2.0), key=lambda s: abs(expected[(2.0, s)][column]))
				phrase = 'no clump model run (up to %d spheres) is within %s at aspect 2 (closest: ms-%d, %+.2f %s)' % (
				        spheres, criterion, closest, expected[(2.0, closest)][column], unit
				)
			else:
				ratio = expected[(2.0, n)][2]
				phrase = 'within %s at aspect 2 you need %d spheres (ms-%d: %+.2f %s), ' % (criterion, n, n, expected[(2.0, n)][column], unit)
				phrase += 'which cost %.3g times as much' % ratio if ratio is not None else 'whose cost was not benchmarked'
			check(phrase in sentences[0], "%s: the aspect-2 take-away lacks %r:\n%s" % (test, phrase, sentences[0]))
			across = [a for a in ASPECTS if a != 1.0]
			n = fewest(expected, across, column, limit)
			if n is None:
				phrase = 'no clump model run is within %s at every one' % criterion
			else:
				worst = max(across, key=lambda a: abs(expected[(a, n)][column]))
				phrase = 'within %s at every one you need %d spheres (worst %+.2f %s at aspect %g)' % (
				        criterion, n, expected[(worst, n)][column], unit, worst
				)
			check(phrase in sentences[2], "%s: the across-aspects take-away lacks %r:\n%s" % (test, phrase, sentences[2]))
		print("checkStudyAccuracy: %s: %s" % (test, ' '.join(sentences[:3])))
	check(compared == sum(len(expectedRows(t)) for t in TESTS), "compared %d cells" % compared)
	figures = {test: os.path.join(folder, 'compare', 'study-%s-accuracy.png' % test) for test in TESTS}
	if 'plots skipped' in output:
		print("checkStudyAccuracy: %s has no matplotlib: figures not checked" % sys.executable)
	else:
		for test in ('packing', 'hopper'):
			check(os.path.isfile(figures[test]) and os.path.getsize(figures[test]) > 10000, "no figure %s" % figures[test])
		check(not os.path.exists(figures['drum']), "a drum accuracy figure without costs: %s" % figures['drum'])
	print("checkStudyAccuracy: %d table cells and 15 take-aways agree with the synthetic values (%s)" % (compared, folder))


checkStudyAccuracy()
