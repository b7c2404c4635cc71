"""What the benchmark scripts share: the machine's description and the median of timed windows."""
import os
import platform
import statistics
import subprocess

LSCPU_FIELDS = ('Model name', 'CPU(s)', 'Thread(s) per core', 'L2 cache', 'L3 cache')
"""lscpu lines kept in the machine's description."""


def machine():
	"""The machine and run environment of a benchmark: CPU model and caches (lscpu), cores, YADE's thread count, Python."""
	from yade import O
	info = {'cpu': platform.processor(), 'cores': os.cpu_count(), 'threads': O.numThreads, 'python': platform.python_version()}
	try:
		for line in subprocess.run(['lscpu'], capture_output=True, text=True).stdout.splitlines():
			key, _, value = line.partition(':')
			if key in LSCPU_FIELDS:
				info[key] = value.strip()
	except OSError:
		pass
	info['cpu'] = info.get('Model name', info['cpu'])
	return info


def median(values):
	"""Median of the values, NaN for none."""
	return statistics.median(values) if values else float('nan')
