#!/usr/bin/python3
"""Compare scenario runs: gather result.json files into a paper-style table (markdown + CSV) and plots.

    /usr/bin/python3 scripts/compare.py out/packing-* [--reference ref.json] [--quantities packingFraction coordination] [--out out/compare]

Runs (result.json written by superellipsoid.scenario.ResultWriter, found recursively under the given folders) are
grouped into *cases*: runs of the same scenario whose inputs agree except for the model (``model``, ``spheres``)
and the bookkeeping inputs (``out``, ``vtkEvery``, ``halfLengths``). A case is labelled by its scenario and the
inputs that vary between the gathered cases. In each case every model (``se``, ``ms-N``) is compared with the
reference value of each quantity: the se run of the case, or a user-supplied value (``--reference``: a JSON object
{quantity: value} for every case, or {case label: {quantity: value}}), which takes precedence.

Outputs in --out: ``comparison.md`` (one table per case: value, difference and relative difference of every
quantity, particles, steps, wall time [s] and time per step [ms]), ``comparison.csv`` (one row per case, model and
quantity), ``<quantity>.png`` (values and differences per case and model) and ``timing.png`` (time per step).
With ``--study`` (the output of scripts/study.py: runs over aspect ratios and seeds) the seeds are replicates and
the outputs are instead ``study.md`` and ``study.csv`` (per aspect ratio and model: mean, seed-to-seed standard deviation
and number of seeds of each quantity; the deviation of each clump model from the super-ellipsoid in units of the
seed scatter, (mean_ms - mean_se) / sqrt((sd_se^2 + sd_ms^2) / 2), the pooled standard deviation of the two models), ``study-<scenario>-<quantity>.png`` (mean +- sd against
the aspect ratio per model; the hopper's discharge rate has Beverloo's rate beside it) and
``study-<scenario>-cost.png`` (wall time per simulated second, log scale). study.md ends with ``## Accuracy against
cost``: per test its main quantity (MAIN_QUANTITY: packing ``packingFractionCentral``, hopper ``dischargeRate``,
drum ``angleOfRepose``), per aspect ratio and clump model the deviation of the mean from the super-ellipsoid's in %
and in pooled seed scatter and the model's cost per simulated second relative to the super-ellipsoid, from
``--costs FILE`` (the JSON of ``scripts/bench/bench_study.py``: paired windows on the study's saved scenes, not the
study's wall times); then the take-away sentences -- the fewest spheres within 1 % of the super-ellipsoid, and within
one pooled seed standard deviation, at aspect 2 and at every aspect ratio other than 1, with their cost ratios, and
the seed scatter at aspect 2 in % (whether three seeds resolve 1 % there) -- beside the paper's conclusion; with costs also ``study-<scenario>-accuracy.png`` (|deviation| in % and in scatter
against the cost ratio, log axes, marker per model, colour per aspect ratio, lines at 1 % and 1 sd).

    /usr/bin/python3 scripts/compare.py out/study/packing --study --costs bench_study.json --out out/study/packing/compare

Needs Python 3 only (no YADE, no numpy); the plots need matplotlib (Debian's /usr/bin/python3 has it, as has
``yade -n -x scripts/compare.py ...``), without it they are skipped.
"""
import argparse
import csv
import glob
import json
import math
import os
import sys

MODEL_INPUTS = ('model', 'spheres')
"""Inputs that select the particle model within a case."""

BOOKKEEPING_INPUTS = ('out', 'vtkEvery', 'halfLengths', 'polyHalfLengths')
"""Inputs that do not define the physical case."""

TIMING = ('wallTime', 'timePerStep')
"""Top-level timing entries of result.json [s]."""


def loadRuns(folders):
	"""All result.json files under the folders, as dicts with an added ``path``; exits if there are none."""
	runs = []
	for folder in folders:
		for path in sorted(glob.glob(os.path.join(folder, '**', 'result.json'), recursive=True)):
			with open(path, encoding='utf-8') as handle:
				run = json.load(handle)
			run['path'] = path
			runs.append(run)
	if not runs:
		sys.exit("compare.py: no result.json under %s" % ', '.join(folders))
	return runs


def modelLabel(run):
	"""'se' or 'ms-N' (N member spheres)."""
	inputs = run['inputs']
	return 'ms-%d' % inputs['spheres'] if inputs['model'] == 'ms' else 'se'


def caseInputs(run):
	"""The inputs that define the physical case (all but the model and bookkeeping ones)."""
	return {k: v for k, v in run['inputs'].items() if k not in MODEL_INPUTS + BOOKKEEPING_INPUTS}


def groupCases(runs):
	"""{case label: {model label: run}}; the label is the scenario and the inputs that vary between the cases."""
	keyed = {}
	for run in runs:
		key = (run.get('scenario', ''), json.dumps(caseInputs(run), sort_keys=True))
		keyed.setdefault(key, []).append(run)
	allInputs = [caseInputs(group[0]) for group in keyed.values()]
	varying = sorted(k for k in set().union(*allInputs) if len({json.dumps(i.get(k)) for i in allInputs}) > 1)
	cases = {}
	for (scenarioName, _), group in keyed.items():
		inputs = caseInputs(group[0])
		label = ' '.join([scenarioName or 'run'] + ['%s=%s' % (k, inputs.get(k)) for k in varying])
		models = {}
		for run in group:
			if modelLabel(run) in models:
				sys.exit(
				        "compare.py: case '%s' has two %s runs: %s and %s" %
				        (label, modelLabel(run), models[modelLabel(run)]['path'], run['path'])
				)
			models[modelLabel(run)] = run
		cases[label] = models
	return cases


def numericQuantities(runs):
	"""Names of the measured scalar numbers present in any run, sorted (a run without one shows '-')."""
	return sorted({k for run in runs for k, v in run['measured'].items() if isinstance(v, (int, float)) and not isinstance(v, bool)})


def referenceValue(references, label, quantity, models):
	"""The reference of a quantity in a case: user-supplied, else the se run's value, else None."""
	perCase = references.get(label)
	if isinstance(perCase, dict) and quantity in perCase:
		return float(perCase[quantity])
	if isinstance(references.get(quantity), (int, float)):
		return float(references[quantity])
	if 'se' in models:
		return models['se']['measured'].get(quantity)
	return None


def modelOrder(label):
	"""Sort key: se first, then ms by number of spheres."""
	return (0, 0) if label == 'se' else (1, int(label.split('-')[1]))


def comparisonRows(cases, quantities, references):
	"""One dict per case, model and quantity: value, reference, difference, relative difference (to |reference|) [-]."""
	rows = []
	for label, models in cases.items():
		for model in sorted(models, key=modelOrder):
			run = models[model]
			for quantity in quantities:
				value = run['measured'].get(quantity)
				reference = referenceValue(references, label, quantity, models)
				difference = value - reference if value is not None and reference is not None else None
				relative = difference / abs(reference) if difference is not None and reference else None
				rows.append(
				        dict(
				                case=label,
				                model=model,
				                quantity=quantity,
				                value=value,
				                reference=reference,
				                difference=difference,
				                relativeDifference=relative,
				                particles=run['particles'],
				                steps=run['steps'],
				                wallTime=run['wallTime'],
				                timePerStep=run['timePerStep']
				        )
				)
	return rows


def _format(value, relative=False):
	if value is None or (isinstance(value, float) and math.isnan(value)):
		return '-'
	return '%+.1f %%' % (100 * value) if relative else '%.4g' % value


def writeMarkdown(path, cases, quantities, rows):
	"""comparison.md: per case a table with one row per model, value (difference, relative difference) per quantity."""
	lookup = {(r['case'], r['model'], r['quantity']): r for r in rows}
	lines = ["# Comparison of particle models", ""]
	for label, models in cases.items():
		lines += [
		        "## %s" % label, "", "| model | particles | steps | wall time [s] | time/step [ms] | " + " | ".join(quantities) + " |",
		        "|---" * (5 + len(quantities)) + "|"
		]
		for model in sorted(models, key=modelOrder):
			run = models[model]
			cells = []
			for quantity in quantities:
				row = lookup[(label, model, quantity)]
				cell = _format(row['value'])
				if row['difference'] is not None and (model != 'se' or row['difference'] != 0):
					cell += " (%s, %s)" % (_format(row['difference']), _format(row['relativeDifference'], relative=True))
				cells.append(cell)
			lines.append(
			        "| %s | %d | %d | %.1f | %.3g | %s |" %
			        (model, run['particles'], run['steps'], run['wallTime'], 1e3 * run['timePerStep'], " | ".join(cells))
			)
		lines.append("")
	lines.append("Differences (absolute, relative) are from the reference: the se run of the case unless a reference value was supplied.")
	with open(path, 'w', encoding='utf-8') as handle:
		handle.write("\n".join(lines) + "\n")


def writeCsv(path, rows):
	"""comparison.csv: the rows of comparisonRows."""
	with open(path, 'w', newline='', encoding='utf-8') as handle:
		writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
		writer.writeheader()
		writer.writerows(rows)


def plotQuantity(path, cases, quantity, rows):
	"""Values (top) and differences from the reference (bottom) of a quantity per case, one series per model."""
	import matplotlib.pyplot as plt
	labels = list(cases)
	models = sorted({r['model'] for r in rows}, key=modelOrder)
	lookup = {(r['case'], r['model']): r for r in rows if r['quantity'] == quantity}
	figure, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(max(6, 1.2 * len(labels)), 6))
	for model in models:
		positions = [k for k, label in enumerate(labels) if (label, model) in lookup]
		top.plot(positions, [lookup[(labels[k], model)]['value'] for k in positions], 'o-', label=model)
		differences = [(k, lookup[(labels[k], model)]['difference']) for k in positions if lookup[(labels[k], model)]['difference'] is not None]
		if differences:
			bottom.plot([k for k, _ in differences], [d for _, d in differences], 'o-', label=model)
	top.set_ylabel(quantity)
	top.legend()
	bottom.axhline(0, color='grey', lw=0.5)
	bottom.set_ylabel('difference from reference')
	bottom.set_xticks(range(len(labels)), labels, rotation=30, ha='right', fontsize=8)
	figure.tight_layout()
	figure.savefig(path, dpi=100)
	plt.close(figure)


def plotTiming(path, cases):
	"""Time per step [ms] per case and model (bars)."""
	import matplotlib.pyplot as plt
	labels = list(cases)
	models = sorted({m for c in cases.values() for m in c}, key=modelOrder)
	width = 0.8 / len(models)
	figure, axis = plt.subplots(figsize=(max(6, 1.2 * len(labels)), 4))
	for n, model in enumerate(models):
		positions = [k for k, label in enumerate(labels) if model in cases[label]]
		axis.bar(
		        [k + (n - (len(models) - 1) / 2) * width for k in positions], [1e3 * cases[labels[k]][model]['timePerStep'] for k in positions],
		        width,
		        label=model
		)
	axis.set_ylabel('wall time per step [ms]')
	axis.set_xticks(range(len(labels)), labels, rotation=30, ha='right', fontsize=8)
	axis.legend()
	figure.tight_layout()
	figure.savefig(path, dpi=100)
	plt.close(figure)


STUDY_QUANTITIES = {
        'packing':
                (
                        'packingFraction', 'packingFractionCentral', 'solidFraction', 'solidFractionCentral', 'coordinationNumber', 'coordinationNumberCentral',
                        'orderParameter'
                ),
        'drum': ('angleOfRepose', 'torque'),
        'hopper': ('dischargeRate', 'beverlooRate', 'rateRatio', 'bulkDensity'),
        'jamming': ('packingFraction', 'coordinationNumberNoRattlers', 'coordinationNumber', 'rattlerFraction', 'nematicOrder'),
}
"""The quantities tabulated and plotted against the aspect ratio, per scenario."""

LITERATURE = {
        ('jamming', 'packingFraction'):
                ("Donev et al. 2004 (spheres 0.64; spheroids up to 0.68-0.71)", [(1.0, 0.64, 0.64), (0.5, 0.68, 0.71), (1.5, 0.68, 0.71)]),
        ('jamming', 'coordinationNumberNoRattlers'): ("Donev et al. 2004 (spheres 6; spheroids ~10)", [(1.0, 6.0, 6.0), (0.5, 10.0, 10.0), (1.5, 10.0, 10.0)]),
}
"""(scenario, quantity): (label, [(aspect ratio, low, high)]) of published values drawn beside the study's points: jammed
frictionless packings of Donev et al. (2004, Science 303: 990), as their abstract states them -- spheres at 0.64 and Z = 6,
spheroids near the aspect ratio of M&M's candies (oblate, ~0.5; their simulations are symmetric in a/b and b/a near
the peak) at 0.68-0.71 with Z ~ 10."""

MAIN_QUANTITY = {'packing': 'packingFractionCentral', 'hopper': 'dischargeRate', 'drum': 'angleOfRepose'}
"""The quantity of each test whose accuracy is weighed against the cost (``## Accuracy against cost``)."""

TOLERANCE_PERCENT = 1.0
"""The accuracy target of the take-away sentences: |deviation from se| within this many per cent."""

SCATTER_UNITS = 1.0
"""The second target: |deviation from se| within this many pooled seed standard deviations."""

SPHERE_MARKERS = {1: 's', 3: '^', 5: 'o', 9: 'D', 17: '*'}
"""Marker of each clump model in the accuracy figures (other sphere counts: 'P')."""

PAPER_CONCLUSION = (
        "You & Zhao (2018), for the three tests together (their abstract): the super-ellipsoid reproduces the packing and flow "
        "of ellipsoids; multi-sphere particles of many spheres are acceptably accurate but take much longer to compute than "
        "the super-ellipsoid, and fewer spheres save computing time at a loss of accuracy."
)
"""The paper's own conclusion, set beside the take-away sentences (paraphrased from its abstract)."""

SE_EQUIVALENT = {'solidFraction': 'packingFraction', 'solidFractionCentral': 'packingFractionCentral'}
"""Quantities that only clump runs report, and the se quantity they equal (a clump's own volume against the ellipsoid's)."""


def _meanAndSpread(values):
	"""(mean, sample standard deviation or None for one value, count) of the non-missing finite values."""
	values = [v for v in values if isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)]
	if not values:
		return None, None, 0
	mean = sum(values) / len(values)
	spread = math.sqrt(sum((v - mean)**2 for v in values) / (len(values) - 1)) if len(values) > 1 else None
	return mean, spread, len(values)


def studyRows(runs):
	"""Per scenario, aspect ratio, model and quantity (STUDY_QUANTITIES and the cost): mean, sd, seeds, and the
	deviation from se in units of se's seed scatter."""
	groups = {}
	for run in runs:
		key = (run.get('scenario', ''), run['inputs']['aspect'], modelLabel(run))
		groups.setdefault(key, []).append(run)
	rows = []
	for (scenarioName, aspect, model), group in sorted(groups.items(), key=lambda item: (item[0][0], item[0][1], modelOrder(item[0][2]))):
		cost = {
		        'wallTime': [r['wallTime'] for r in group],
		        'wallPerSimulatedSecond': [r['wallTime'] / (r['steps'] * r['measured']['timeStep']) for r in group]
		}
		for quantity in STUDY_QUANTITIES.get(scenarioName, ()) + tuple(cost):
			name = SE_EQUIVALENT.get(quantity, quantity) if model == 'se' else quantity
			values = cost[quantity] if quantity in cost else [r['measured'].get(name) for r in group]
			mean, spread, count = _meanAndSpread(values)
			rows.append(dict(scenario=scenarioName, aspect=aspect, model=model, quantity=quantity, mean=mean, sd=spread, seeds=count))
	reference = {(r['scenario'], r['aspect'], r['quantity']): r for r in rows if r['model'] in ('se',)}
	for row in rows:
		se = reference.get((row['scenario'], row['aspect'], row['quantity']))
		usable = se is not None and row['model'] != 'se' and row['mean'] is not None and se['mean'] is not None
		scatter = _pooledScatter(se['sd'], row['sd']) if usable else None
		row['deviationInScatter'] = (row['mean'] - se['mean']) / scatter if scatter else None
	return rows


def _pooledScatter(first, second):
	"""Seed-to-seed standard deviation pooled over two models, sqrt((sd1^2 + sd2^2) / 2); the one known if the other
	model has a single seed; None if neither is known."""
	known = [sd for sd in (first, second) if sd is not None]
	return math.sqrt(sum(sd * sd for sd in known) / len(known)) if known else None


def writeStudy(folder, rows, extra=()):
	"""study.md (one table per scenario and quantity: aspect ratios down, models across, then the lines `extra`) and
	study.csv."""
	with open(os.path.join(folder, 'study.csv'), 'w', newline='', encoding='utf-8') as handle:
		writer = csv.DictWriter(handle, fieldnames=list(rows[0]))
		writer.writeheader()
		writer.writerows(rows)
	lines = [
	        '# Study: models against aspect ratio', '',
	        'Cells: mean ± seed-to-seed standard deviation (number of seeds) [deviation from se in units of the pooled seed scatter of the two models].', ''
	]
	for scenarioName in sorted({r['scenario'] for r in rows}):
		scenarioRows = [r for r in rows if r['scenario'] == scenarioName]
		models = sorted({r['model'] for r in scenarioRows}, key=modelOrder)
		aspects = sorted({r['aspect'] for r in scenarioRows})
		lookup = {(r['aspect'], r['model'], r['quantity']): r for r in scenarioRows}
		for quantity in dict.fromkeys(r['quantity'] for r in scenarioRows):
			lines += ['## %s: %s' % (scenarioName, quantity), '', '| aspect | ' + ' | '.join(models) + ' |', '|---:' + '|---' * len(models) + '|']
			for aspect in aspects:
				lines.append('| %g | ' % aspect + ' | '.join(_studyCell(lookup.get((aspect, model, quantity))) for model in models) + ' |')
			lines.append('')
	lines += list(extra)
	with open(os.path.join(folder, 'study.md'), 'w', encoding='utf-8') as handle:
		handle.write('\n'.join(lines) + '\n')


def _studyCell(row):
	if row is None or row['mean'] is None:
		return '-'
	cell = '%.4g' % row['mean'] + (' ± %.2g' % row['sd'] if row['sd'] is not None else '') + ' (%d)' % row['seeds']
	if row['deviationInScatter'] is not None:
		cell += ' [%+.1f]' % row['deviationInScatter']
	return cell


def plotStudy(folder, rows):
	"""study-<scenario>-<quantity>.png: mean +- sd against the aspect ratio (log scale), one line per model; the
	cost (wall time per simulated second) as study-<scenario>-cost.png on a log scale."""
	import matplotlib.pyplot as plt
	for scenarioName, quantity in dict.fromkeys((r['scenario'], r['quantity']) for r in rows):
		if quantity == 'wallTime':
			continue  # runs of one protocol simulate different times: the cost is per simulated second
		figure, axis = plt.subplots(figsize=(6, 4))
		selected = [r for r in rows if r['scenario'] == scenarioName and r['quantity'] == quantity and r['mean'] is not None]
		sphere = [r for r in selected if r['model'] == 'ms-1']  # every clump model is the one-sphere clump at aspect 1
		for model in sorted({r['model'] for r in selected} - {'ms-1'}, key=modelOrder):
			own = [r for r in selected if r['model'] == model]
			points = sorted((r['aspect'], r['mean'], r['sd'] or 0.0) for r in own + (sphere if model != 'se' else []))
			axis.errorbar([p[0] for p in points], [p[1] for p in points], yerr=[p[2] for p in points], marker='o', capsize=3, label=model)
		if scenarioName == 'hopper' and quantity == 'dischargeRate':
			beverloo = sorted(
			        (r['aspect'], r['mean']) for r in rows if r['scenario'] == 'hopper' and r['quantity'] == 'beverlooRate' and r['model'] == 'se'
			)
			axis.plot([p[0] for p in beverloo], [p[1] for p in beverloo], 'k--', label="Beverloo (se bulk density)")
		if (scenarioName, quantity) in LITERATURE:
			label, ranges = LITERATURE[(scenarioName, quantity)]
			axis.errorbar(
			        [a for a, _, _ in ranges], [(lo + hi) / 2 for _, lo, hi in ranges],
			        yerr=[(hi - lo) / 2 for _, lo, hi in ranges],
			        fmt='ks',
			        mfc='none',
			        capsize=4,
			        label=label
			)
		aspects = sorted({r['aspect'] for r in selected})
		axis.set_xscale('log')
		axis.set_xticks(aspects, ['%g' % a for a in aspects])
		axis.minorticks_off()
		axis.set_xlabel('aspect ratio (< 1 oblate, > 1 prolate)')
		cost = quantity == 'wallPerSimulatedSecond'
		if cost:
			axis.set_yscale('log')
		axis.set_ylabel('wall time per simulated second [s]' if cost else quantity)
		axis.set_title(scenarioName)
		axis.legend(fontsize=8)
		figure.tight_layout()
		figure.savefig(os.path.join(folder, 'study-%s-%s.png' % (scenarioName, 'cost' if cost else quantity)), dpi=100)
		plt.close(figure)


def loadCosts(path):
	"""The cost ratios of a benchmark JSON (scripts/bench/bench_study.py): {(test, aspect, model): {'ratio', 'range'}}."""
	with open(path, encoding='utf-8') as handle:
		bench = json.load(handle)
	costs = {}
	for test, aspects in bench.get('results', {}).items():
		for aspect, models in aspects.items():
			for model, figures in models.items():
				costs[(test, round(float(aspect), 6), model)] = {'ratio': figures['ratioToSe'], 'range': figures.get('ratioToSeRange')}
	return costs


def accuracyRows(rows, costs=None):
	"""Per test with a MAIN_QUANTITY, aspect ratio and clump model: the deviation of the main quantity's mean from se's in
	per cent of |se| and in pooled seed scatter, that pooled scatter in per cent of |se| (None with one seed of each),
	and the model's cost ratio to se from `costs` (loadCosts; None without)."""
	costs = costs or {}
	lookup = {(r['scenario'], r['aspect'], r['model'], r['quantity']): r for r in rows}
	result = []
	for row in rows:
		quantity = MAIN_QUANTITY.get(row['scenario'])
		if row['quantity'] != quantity or row['model'] == 'se' or row['mean'] is None:
			continue
		se = lookup.get((row['scenario'], row['aspect'], 'se', quantity))
		if se is None or not se['mean']:
			continue
		cost = costs.get((row['scenario'], round(float(row['aspect']), 6), row['model']), {})
		pooled = _pooledScatter(se['sd'], row['sd'])
		result.append(
		        dict(
		                scenario=row['scenario'],
		                aspect=row['aspect'],
		                model=row['model'],
		                spheres=int(row['model'].split('-')[1]),
		                quantity=quantity,
		                seMean=se['mean'],
		                mean=row['mean'],
		                deviationPercent=100.0 * (row['mean'] - se['mean']) / abs(se['mean']),
		                deviationInScatter=row['deviationInScatter'],
		                scatterPercent=None if pooled is None else 100.0 * pooled / abs(se['mean']),
		                costRatio=cost.get('ratio'),
		                costRange=cost.get('range')
		        )
		)
	return result


def _times(value):
	return '-' if value is None else '%.3g' % value


def _fewestWithin(candidates, measure, limit):
	"""The row of fewest spheres among `candidates` whose |measure| <= limit, or None."""
	within = [r for r in candidates if r[measure] is not None and abs(r[measure]) <= limit]
	return min(within, key=lambda r: r['spheres']) if within else None


def _atAspectPhrase(candidates, measure, limit, unit, criterion, aspect):
	"""The part of a take-away sentence for one aspect ratio and one criterion."""
	best = _fewestWithin(candidates, measure, limit)
	if best is None:
		known = [r for r in candidates if r[measure] is not None]
		if not known:
			return "the seed scatter is unknown at aspect %g (one seed per model)" % aspect
		closest = min(known, key=lambda r: abs(r[measure]))
		return "no clump model run (up to %d spheres) is within %s at aspect %g (closest: %s, %+.2f%s)" % (
		        max(r['spheres'] for r in candidates), criterion, aspect, closest['model'], closest[measure], unit
		)
	text = "within %s at aspect %g you need %d spheres (%s: %+.2f%s), " % (criterion, aspect, best['spheres'], best['model'], best[measure], unit)
	text += "which cost %s times as much" % _times(best['costRatio']) if best['costRatio'] is not None else "whose cost was not benchmarked"
	if best['costRange']:
		text += " (paired windows %s-%s)" % tuple(_times(x) for x in best['costRange'])
	outside = [r for r in candidates if r['spheres'] > best['spheres'] and r[measure] is not None and abs(r[measure]) > limit]
	if outside:
		text += ", though %s is not (%s)" % (', '.join(r['model'] for r in outside), ', '.join('%+.2f%s' % (r[measure], unit) for r in outside))
	return text


def _acrossPhrase(accuracy, aspects, measure, limit, unit, criterion):
	"""The part of a take-away sentence over all `aspects`: the fewest spheres within the limit at every one."""
	bySpheres = {}
	for row in accuracy:
		if row['aspect'] in aspects:
			bySpheres.setdefault(row['spheres'], {})[row['aspect']] = row
	qualified = [
	        n for n, perAspect in bySpheres.items()
	        if set(perAspect) == set(aspects) and all(r[measure] is not None and abs(r[measure]) <= limit for r in perAspect.values())
	]
	if not qualified and all(r[measure] is None for perAspect in bySpheres.values() for r in perAspect.values()):
		return "the seed scatter is unknown (one seed per model)"
	if not qualified:
		return "no clump model run is within %s at every one" % criterion
	n = min(qualified)
	rows = list(bySpheres[n].values())
	worst = max(rows, key=lambda r: abs(r[measure]))
	ratios = [r['costRatio'] for r in rows if r['costRatio'] is not None]
	cost = "%s-%s times as much" % (_times(min(ratios)), _times(max(ratios))) if ratios else "cost not benchmarked"
	return "within %s at every one you need %d spheres (worst %+.2f%s at aspect %g), costing %s" % (
	        criterion, n, worst[measure], unit, worst['aspect'], cost
	)


def _resolutionSentence(candidates, aspect):
	"""Whether the seeds resolve TOLERANCE_PERCENT at `aspect`: the range of the pooled seed scatter in % of se over the
	clump models there, and when it exceeds the tolerance, that the per-cent criterion is within the noise."""
	scatters = [r['scatterPercent'] for r in candidates if r['scatterPercent'] is not None]
	if not scatters:
		return None
	low, high = min(scatters), max(scatters)
	span = '%.2g' % low if '%.2g' % low == '%.2g' % high else '%.2g-%.2g' % (low, high)
	text = "The pooled seed sd at aspect %g is %s %% of the super-ellipsoid's" % (aspect, span)
	if low > TOLERANCE_PERCENT:
		return text + ", more than the %g %% asked: these seeds do not resolve the per-cent criterion there, read the scatter one." % TOLERANCE_PERCENT
	return text + "."


def takeAways(accuracy, scenarioName, aspect=2.0):
	"""The sentences a user takes away for one test: the fewest spheres within TOLERANCE_PERCENT of se, and within
	SCATTER_UNITS pooled seed standard deviations, at `aspect` and at every aspect ratio other than 1 (where the
	one-sphere clump is the only clump), each with its cost ratio; and how large the seed scatter is at `aspect`
	against TOLERANCE_PERCENT (_resolutionSentence)."""
	rows = [r for r in accuracy if r['scenario'] == scenarioName]
	if not rows:
		return []
	quantity = rows[0]['quantity']
	percent = ('%g %% of the super-ellipsoid' % TOLERANCE_PERCENT, 'deviationPercent', TOLERANCE_PERCENT, ' %')
	scatter = ('%g pooled seed sd of the super-ellipsoid' % SCATTER_UNITS, 'deviationInScatter', SCATTER_UNITS, ' sd')
	sentences = []
	atAspect = [r for r in rows if abs(r['aspect'] - aspect) < 1e-9]
	if atAspect:
		phrases = [_atAspectPhrase(atAspect, measure, limit, unit, criterion, aspect) for criterion, measure, limit, unit in (percent, scatter)]
		sentences.append("%s (%s): %s; %s." % (scenarioName, quantity, phrases[0], phrases[1]))
		resolution = _resolutionSentence(atAspect, aspect)
		if resolution:
			sentences.append(resolution)
	aspects = sorted({r['aspect'] for r in rows if r['aspect'] != 1.0})
	if len(aspects) > 1:
		phrases = [_acrossPhrase(rows, aspects, measure, limit, unit, criterion) for criterion, measure, limit, unit in (percent, scatter)]
		sentences.append("Across the aspect ratios %s: %s; %s." % (', '.join('%g' % a for a in aspects), phrases[0], phrases[1]))
	return sentences


def accuracyLines(accuracy, costsGiven):
	"""The study.md section ``## Accuracy against cost``: per test a table (aspect ratios down, clump models across)
	and its take-away sentences beside the paper's conclusion."""
	lines = [
	        '## Accuracy against cost', '',
	        'Per test its main quantity; cells: deviation of the clump model\'s mean from the super-ellipsoid\'s in %% of it '
	        '[in pooled seed scatter] and its cost per simulated second relative to the super-ellipsoid, median of the '
	        'paired benchmark windows (their range)%s.' % ('' if costsGiven else '; no cost given (compare.py --costs)'), ''
	]
	for scenarioName in sorted({r['scenario'] for r in accuracy}):
		rows = [r for r in accuracy if r['scenario'] == scenarioName]
		models = sorted({r['model'] for r in rows}, key=modelOrder)
		lookup = {(r['aspect'], r['model']): r for r in rows}
		lines += [
		        '### %s: %s' % (scenarioName, rows[0]['quantity']), '', '| aspect | se | ' + ' | '.join(models) + ' |',
		        '|---:|---' + '|---' * len(models) + '|'
		]
		for aspect in sorted({r['aspect'] for r in rows}):
			se = next(r['seMean'] for r in rows if r['aspect'] == aspect)
			lines.append('| %g | %.4g | ' % (aspect, se) + ' | '.join(_accuracyCell(lookup.get((aspect, model))) for model in models) + ' |')
		lines.append('')
		lines += ['- %s' % sentence for sentence in takeAways(accuracy, scenarioName)]
		lines += ['- %s' % PAPER_CONCLUSION, '']
	return lines


def _accuracyCell(row):
	if row is None:
		return '-'
	cell = '%+.2f %%' % row['deviationPercent']
	cell += ' [%+.2f]' % row['deviationInScatter'] if row['deviationInScatter'] is not None else ' [-]'
	cell += ', %sx' % _times(row['costRatio'])
	if row['costRange']:
		cell += ' (%s-%s)' % tuple(_times(x) for x in row['costRange'])
	return cell


def plotAccuracy(folder, accuracy):
	"""study-<scenario>-accuracy.png: |deviation from se| of the main quantity in % (left) and in pooled seed scatter
	(right) against the cost per simulated second relative to se (log axes, the paired windows' range as x error
	bars); one point per clump model and aspect ratio, marker per model, colour per aspect ratio; the 1 % and
	1-scatter lines. Points without a cost ratio are left out; a test without any gets no figure. Deviations below the
	axis floor are drawn on it."""
	import matplotlib.pyplot as plt
	from matplotlib.lines import Line2D
	from matplotlib.ticker import FormatStrFormatter
	for scenarioName in sorted({r['scenario'] for r in accuracy}):
		rows = [r for r in accuracy if r['scenario'] == scenarioName and r['costRatio'] is not None]
		if not rows:
			continue
		aspects = sorted({r['aspect'] for r in rows})
		colours = {a: plt.cm.viridis(k / max(1, len(aspects) - 1)) for k, a in enumerate(aspects)}
		figure, panels = plt.subplots(1, 2, figsize=(11, 4.5), sharex=True)
		for panel, measure, floor, limit, label in (
		        (panels[0], 'deviationPercent', 0.01, TOLERANCE_PERCENT, '|deviation from se| [%]'),
		        (panels[1], 'deviationInScatter', 0.01, SCATTER_UNITS, '|deviation from se| [pooled seed sd]'),
		):
			for row in rows:
				if row[measure] is None:
					continue
				low, high = row['costRange'] or (row['costRatio'], row['costRatio'])
				panel.errorbar(
				        [row['costRatio']], [max(floor, abs(row[measure]))],
				        xerr=[[row['costRatio'] - low], [high - row['costRatio']]],
				        fmt=SPHERE_MARKERS.get(row['spheres'], 'P'),
				        color=colours[row['aspect']],
				        markersize=7,
				        capsize=2
				)
			panel.axhline(limit, color='k', lw=0.8, ls='--')
			panel.axvline(1.0, color='grey', lw=0.5)
			panel.set_xscale('log')
			panel.set_yscale('log')
			for axis in (panel.xaxis, panel.yaxis):
				axis.set_major_formatter(FormatStrFormatter('%g'))
			costs = [r['costRatio'] for r in rows]
			if max(costs) < 10 * min(costs):  # within a decade: label the minor ticks too
				panel.xaxis.set_minor_formatter(FormatStrFormatter('%g'))
			panel.tick_params(axis='x', which='minor', labelsize=7)
			panel.set_xlabel('cost per simulated second / super-ellipsoid\'s')
			panel.set_ylabel(label)
		models = sorted({r['model'] for r in rows}, key=modelOrder)
		handles = [Line2D([], [], ls='', marker=SPHERE_MARKERS.get(int(m.split('-')[1]), 'P'), color='k', label=m) for m in models]
		handles += [Line2D([], [], ls='', marker='o', color=colours[a], label='aspect %g' % a) for a in aspects]
		panels[1].legend(handles=handles, fontsize=8, loc='best')
		figure.suptitle(
		        '%s: %s, accuracy against cost (dashed: %g %%, %g seed sd)' % (scenarioName, rows[0]['quantity'], TOLERANCE_PERCENT, SCATTER_UNITS)
		)
		figure.tight_layout()
		figure.savefig(os.path.join(folder, 'study-%s-accuracy.png' % scenarioName), dpi=100)
		plt.close(figure)


def writeStudyOutputs(folder, runs, costs=None):
	"""study.md (with ``## Accuracy against cost``), study.csv and the plots against the aspect ratio and against the
	cost (`costs`: loadCosts' dict, or None); prints study.md."""
	rows = studyRows(runs)
	accuracy = accuracyRows(rows, costs)
	writeStudy(folder, rows, accuracyLines(accuracy, costs is not None) if accuracy else [])
	if _matplotlib():
		plotStudy(folder, rows)
		plotAccuracy(folder, accuracy)
	with open(os.path.join(folder, 'study.md'), encoding='utf-8') as handle:
		print(handle.read())


def _matplotlib():
	"""Whether matplotlib can plot here (Agg backend); a message if not."""
	try:
		import matplotlib
		matplotlib.use('Agg')
	except ImportError:
		print("compare.py: matplotlib is not installed for %s: plots skipped (Debian's /usr/bin/python3 or yade have it)" % sys.executable)
		return False
	return True


def main(argv=None):
	parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
	parser.add_argument('folders', nargs='+', help="folders searched recursively for result.json")
	parser.add_argument('--quantities', nargs='+', help="measured quantities to compare (default: every scalar present in all runs)")
	parser.add_argument('--reference', help="JSON file of reference values: {quantity: value} or {case label: {quantity: value}}")
	parser.add_argument('--out', default='out/compare', help="output folder; default %(default)s")
	parser.add_argument(
	        '--study',
	        action='store_true',
	        help="instead of the per-case tables: the study tables and plots against the aspect ratio (seeds as replicates)"
	)
	parser.add_argument(
	        '--costs',
	        help="with --study: a JSON of scripts/bench/bench_study.py, the models' cost ratios to se for the accuracy-against-cost "
	        "table and figures"
	)
	options = parser.parse_args(argv)
	if options.costs and not options.study:
		parser.error("--costs goes with --study")
	runs = loadRuns(options.folders)
	references = {}
	if options.reference:
		with open(options.reference, encoding='utf-8') as handle:
			references = json.load(handle)
	available = numericQuantities(runs)
	quantities = options.quantities or available
	missing = [q for q in quantities if q not in available]
	if missing:
		parser.error("quantities %s are not measured scalars of any run; available: %s" % (', '.join(missing), ', '.join(available)))
	os.makedirs(options.out, exist_ok=True)
	if options.study:
		writeStudyOutputs(options.out, runs, loadCosts(options.costs) if options.costs else None)
		return
	cases = groupCases(runs)
	rows = comparisonRows(cases, quantities, references)
	writeMarkdown(os.path.join(options.out, 'comparison.md'), cases, quantities, rows)
	writeCsv(os.path.join(options.out, 'comparison.csv'), rows)
	if _matplotlib():
		for quantity in quantities:
			plotQuantity(os.path.join(options.out, quantity + '.png'), cases, quantity, rows)
		plotTiming(os.path.join(options.out, 'timing.png'), cases)
	with open(os.path.join(options.out, 'comparison.md'), encoding='utf-8') as handle:
		print(handle.read())


if __name__ == '__main__':
	main()
