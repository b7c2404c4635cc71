"""What a scenario run writes: result.json (strict JSON), CSV time series written as the run goes, PNG plots, VTK
snapshots of closed particle surfaces and the contact network (superellipsoid.export), progress lines."""
import argparse
import json
import math
import os
import sys
import time

import numpy as np

from yade import O

from .export import VtkSeries
from .measures import kineticEnergy


class ResultWriter:
	"""Outputs of one scenario run in the folder `out`.

	* :meth:`series` appends a row to ``<name>.csv`` (header from the first row's keys) and flushes it, so a killed
	  run keeps its time series;
	* :meth:`progress` prints step, simulated time, kinetic energy, elapsed wall time and the ETA;
	* :meth:`snapshot` writes a VTK snapshot of the particles with :class:`superellipsoid.export.VtkSeries` (the code of
	  ``export.vtk`` and ``export.VtkRecorder``): ``vtk/particles_<step>.vtu`` (closed surface meshes, clump members as
	  spheres, with the cell data ``particle``, ``kind``, ``color``, ``halfLengths``, ``shapeIndices``, ``velocity``,
	  ``angularVelocity``, ``axis``) and ``vtk/contacts_<step>.vtp`` (the contact network), binary compressed VTK XML,
	  listed by the series ``particles.pvd`` and ``contacts.pvd`` (see :mod:`superellipsoid.export`); :meth:`maybeSnapshot`
	  does so when ``vtkEvery`` steps have passed since the last one (checked whenever it is called);
	* :meth:`finish` saves the final scene as ``scene.yade.gz`` (open it with ``yade``, or draw it with
	  ``scripts/render.py``) and writes ``result.json`` (``scenario``: the script's name, inputs, measured quantities, ``particles``, ``steps``, ``wallTime`` [s],
	  ``timePerStep`` [s]) as strict JSON: a quantity without a value (an :class:`Undefined`, or NaN) is null and
	  ``measured.undefined`` gives the reason and ``<name>.png`` plots of every series against its first column (matplotlib, Agg).
	"""

	def __init__(self, out, inputs, vtkEvery=0, meshSubdivisions=12):
		"""
		:param str out: output folder (created).
		:param inputs: the options (an argparse Namespace or a dict), stored under ``inputs`` in result.json.
		:param int vtkEvery: steps between VTK snapshots (0: none).
		:param int meshSubdivisions: mesh cells along a particle's shortest half-length (:meth:`Superellipsoid.surfaceMesh`;
		  12 keeps the enclosed volume within 1 % of the exact one; ``export.DEFAULT_SUBDIVISIONS``, lighter, does not).
		  Points are written in double precision.
		"""
		self.out = out
		os.makedirs(out, exist_ok=True)
		self.inputs = {k: _jsonValue(v) for k, v in (vars(inputs) if isinstance(inputs, argparse.Namespace) else dict(inputs)).items()}
		self.vtkEvery = int(vtkEvery)
		self.meshSubdivisions = meshSubdivisions
		self.start = time.time()
		self.startStep = O.iter
		self.lastSnapshot = None
		self.files = {}
		self.vtk = None  # the VtkSeries, made at the first snapshot

	def series(self, name, **values):
		"""Append one row of `values` (numbers) to ``<out>/<name>.csv``; the first call fixes the columns."""
		if name not in self.files:
			handle = open(os.path.join(self.out, name + '.csv'), 'w')
			handle.write(','.join(values) + '\n')
			self.files[name] = (handle, list(values))
		handle, columns = self.files[name]
		handle.write(','.join(repr(float(values[c])) for c in columns) + '\n')
		handle.flush()

	def progress(self, fraction, ids, note=''):
		"""Print a progress line: step, simulated time [s], kinetic energy of `ids` [J], wall time, ETA from `fraction`
		(estimated share of the run done, in [0, 1]) and a free note."""
		elapsed = time.time() - self.start
		eta = elapsed * (1.0 - fraction) / fraction if fraction > 0 else float('nan')
		print("step %7d  t = %.4f s  Ek = %.3e J  wall %6.1f s  ETA %6.1f s  %s" % (O.iter, O.time, kineticEnergy(ids), elapsed, eta, note), flush=True)

	def maybeSnapshot(self, ids):
		"""Write a VTK snapshot of `ids` if vtkEvery > 0 and at least vtkEvery steps passed since the last one."""
		if self.vtkEvery > 0 and (self.lastSnapshot is None or O.iter - self.lastSnapshot >= self.vtkEvery):
			self.snapshot(ids)

	def snapshot(self, ids):
		"""Write ``<out>/vtk/particles_<step>.vtu`` (the surface meshes of the particles `ids`) and
		``<out>/vtk/contacts_<step>.vtp`` (their contact network), and add both to the series ``<out>/particles.pvd``
		and ``<out>/contacts.pvd`` (ParaView opens a series as an animation over the simulation time); return the
		particles file's path."""
		if self.vtk is None:
			self.vtk = VtkSeries(self.out, subdivisions=self.meshSubdivisions, doublePoints=True)
		path = self.vtk.write(ids)['particles']
		self.lastSnapshot = O.iter
		return path

	def finish(self, measured, ids):
		"""Write result.json (inputs, measured dict, particles = len(ids), steps, wallTime, timePerStep), the final
		scene (scene.yade.gz) and the plots; close the CSV files; return the result dict."""
		for handle, _ in self.files.values():
			handle.close()
		wallTime = time.time() - self.start
		steps = O.iter - self.startStep
		result = {
		        'scenario': os.path.splitext(os.path.basename(sys.argv[0]))[0] if sys.argv and sys.argv[0] else '',
		        'inputs': self.inputs,
		        'measured': _measuredJson(measured),
		        'particles': len(ids),
		        'steps': steps,
		        'wallTime': wallTime,
		        'timePerStep': wallTime / steps if steps else None,
		}
		with open(os.path.join(self.out, 'result.json'), 'w') as handle:
			json.dump(result, handle, indent=1, sort_keys=True, allow_nan=False)
		O.save(os.path.join(self.out, 'scene.yade.gz'))
		for name in self.files:
			_plotSeries(os.path.join(self.out, name + '.csv'), os.path.join(self.out, name + '.png'))
		return result


class Undefined:
	"""A measured quantity without a value in this run, and why: null in result.json, the reason under
	``measured.undefined``; printed as ``null (reason)``."""

	def __init__(self, reason):
		self.reason = reason

	def __str__(self):
		return 'null (%s)' % self.reason

	__repr__ = __str__


NOT_FINITE = 'not a finite number: computed from too few samples or from an undefined quantity'
"""The reason recorded for a NaN or infinite measured value that came without an Undefined."""


def _measuredJson(measured):
	"""The measured dict as strict JSON: Undefined and non-finite numbers become null, and ``undefined`` maps each
	such key to its reason (absent when every value is defined)."""
	values, reasons = {}, {}
	for key, value in measured.items():
		if isinstance(value, Undefined):
			values[key], reasons[key] = None, value.reason
			continue
		values[key] = _jsonValue(value)
		if _hasNonFinite(values[key]):
			values[key], reasons[key] = _finiteOrNone(values[key]), NOT_FINITE
	if reasons:
		values['undefined'] = reasons
	return values


def _hasNonFinite(value):
	if isinstance(value, float):
		return not math.isfinite(value)
	return isinstance(value, list) and any(_hasNonFinite(v) for v in value)


def _finiteOrNone(value):
	if isinstance(value, list):
		return [_finiteOrNone(v) for v in value]
	return None if isinstance(value, float) and not math.isfinite(value) else value


def formatMeasured(result, key):
	"""A measured value of a result for the printed summary: the value, or ``null (reason)``."""
	value = result['measured'][key]
	reason = result['measured'].get('undefined', {}).get(key)
	return 'null (%s)' % reason if reason else str(value)


def _jsonValue(value):
	"""A JSON-serialisable copy: tuples/vectors to lists, numpy scalars to floats."""
	if isinstance(value, (str, bool, int)) or value is None:
		return value
	if isinstance(value, dict):
		return {k: _jsonValue(v) for k, v in value.items()}
	try:
		return float(value)
	except TypeError:
		return [_jsonValue(v) for v in value]


def _isEnergy(column):
	"""Whether a series column is a kinetic energy (plotted on a log axis)."""
	return column.startswith('ke') or 'kineticEnergy' in column


def _plotSeries(csvPath, pngPath):
	"""Plot every column of a CSV file against its first column, one panel per column (kinetic energies on a log
	axis), into a PNG."""
	import matplotlib
	matplotlib.use('Agg')
	import matplotlib.pyplot as plt
	with open(csvPath) as handle:
		columns = handle.readline().strip().split(',')
	data = np.loadtxt(csvPath, delimiter=',', skiprows=1, ndmin=2)
	if len(data) == 0 or len(columns) < 2:
		return
	figure, panels = plt.subplots(len(columns) - 1, 1, sharex=True, figsize=(6, 1.8 * (len(columns) - 1) + 0.6), squeeze=False)
	for k, panel in enumerate(panels[:, 0], start=1):
		panel.plot(data[:, 0], data[:, k])
		panel.set_ylabel(columns[k])
		if _isEnergy(columns[k]) and np.all(data[:, k] > 0):
			panel.set_yscale('log')  # kinetic energy spans decades while a bed settles
	panels[-1, 0].set_xlabel(columns[0])
	figure.tight_layout()
	figure.savefig(pngPath, dpi=100)
	plt.close(figure)
