# -*- coding: utf-8
# The GUI draws super-ellipsoids: a saved scene of two super-ellipsoids (elongated, blocky), a poly-super-ellipsoid
# (a tablet, flat with one domed face: 2.3 times as wide as tall, not 1.6 or 4.7 as either face doubled), a 5-sphere clump,
# a sphere and a facet floor, each particle in its own saturated colour on a white background, rendered by
# scripts/render.py under Xvfb from the front. Every particle must appear as a blob of its colour, in the left-to-right
# order of the particles' x positions, with the elongated particle wider than tall (its long axis is x); a copy of
# the blocky particle with wire=True is drawn as lines: 10 to 70 % of the solid one's pixels (measured 49 % at the
# default quality; a solid drawing gives 100 %). The same
# scene rendered with only the core plugin (no libsuperellipsoid_gl.so) must show none of the super-ellipsoids while the
# clump and the sphere (YADE's own renderer) still appear: the pixels come from Gl1_Superellipsoid, not from elsewhere.
# Thresholds: a blob needs 300 pixels (the smallest particle, the sphere, classifies 1 014 pixels at 640 x 480, the
# same in three renders: Mesa's software rasteriser is deterministic, so the margin covers other drivers and lighting);
# "absent" is below 30 (0 measured without the renderer, outside the scale bar's corner).
# Then scripts/bench/bench_render.py runs on a tiny scene and writes its JSON (every script runs in CI).
# Fails with a clear message when xvfb-run, the display or the renderer library is missing (never skips).
#   YADE_PREFIX=build/overlay PYTHONPATH=py python3 tests/gui/checkRenderPixels.py
import glob
import json
import os
import shutil
import sys
import tempfile

import matplotlib.image
import numpy as np

from superellipsoid.devtools.testing import runLogged

HERE = os.path.dirname(os.path.abspath(__file__))
RENDER = os.path.join(HERE, '..', '..', 'scripts', 'render.py')
BENCH_RENDER = os.path.join(HERE, '..', '..', 'scripts', 'bench', 'bench_render.py')

PARTICLES = [  # name, builder call (Python run inside yade), colour, x position [m]
        ('elongated', "superellipsoid((-0.06, 0, 0.012), (0.02, 0.01, 0.01), color=(1, 0, 0))", (1, 0, 0), -0.06),
        ('blocky', "superellipsoid((-0.015, 0, 0.012), (0.012, 0.012, 0.012), (6, 6), color=(0, 1, 0))", (0, 1, 0), -0.015),
        ('tablet', "polySuperellipsoid((0.025, 0, 0.012), (0.014, 0.014, 0.014, 0.014, 0.009, 0.003), color=(0, 0, 1))", (0, 0, 1), 0.025),
        ('wire', "superellipsoid((-0.015, 0, 0.05), (0.012, 0.012, 0.012), (6, 6), color=(0, 1, 1), wire=True)", (0, 1, 1), -0.015),
]
YADE_DRAWN = [
        ('clump', "multisphere((0.065, 0, 0.012), (0.016, 0.008, 0.008), 5, color=(1, 1, 0))", (1, 1, 0), 0.065),
        ('sphere', "sphere((0.1, 0, 0.012), 0.009, color=(1, 0, 1))", (1, 0, 1), 0.1),
]
SCENE = """
from superellipsoid import multisphere, polySuperellipsoid, superellipsoid
from yade.utils import sphere
from yade import geom
for body in [%s]:
	if isinstance(body, int): continue
	O.bodies.append(body)
O.bodies.append(geom.facetBox((0.02, 0, -0.002), (0.1, 0.03, 0.002), wallMask=16, color=(0.6, 0.6, 0.6)))
O.save(%r)
"""
BLOB, ABSENT = 300, 30
OVERLAY = (60, 120)  # rows, columns of the top-left corner where the view draws its scale bar


def fail(message):
	sys.exit("checkRenderPixels: FAILED: " + message)


def overlayLibDir():
	prefix = os.environ.get('YADE_PREFIX', '')
	found = glob.glob(os.path.join(prefix, 'lib', '*', 'yade*', 'superellipsoid', 'libsuperellipsoid.so'))
	if not prefix or not found:
		fail("YADE_PREFIX=%r holds no superellipsoid plugin (set it to the build's overlay)" % prefix)
	folder = os.path.dirname(found[0])
	if not os.path.isfile(os.path.join(folder, 'libsuperellipsoid_gl.so')):
		fail("the renderer library libsuperellipsoid_gl.so was not built in %s (Qt5, OpenGL or GLUT missing: ./setup.sh installs them)" % folder)
	return os.path.dirname(folder)


def coreOnlyPrefix(libDir, folder):
	"""A YADE_PREFIX overlay like the build's but without the renderer library."""
	relative = os.path.relpath(libDir, os.environ['YADE_PREFIX'])
	target = os.path.join(folder, 'core-only', relative)
	os.makedirs(os.path.join(target, 'superellipsoid'))
	os.symlink(os.path.realpath(os.path.join(libDir, 'py')), os.path.join(target, 'py'))
	shutil.copy(os.path.join(libDir, 'superellipsoid', 'libsuperellipsoid.so'), os.path.join(target, 'superellipsoid'))
	return os.path.join(folder, 'core-only')


def run(command, prefix, folder, name):
	status, output = runLogged(command, folder, name, {'YADE_PREFIX': prefix})
	if status != 0:
		fail("%s failed (exit %d):\n%s" % (' '.join(command), status, output[-2000:]))


def underXvfb(arguments):
	xvfb = shutil.which('xvfb-run')
	if not xvfb:
		fail("xvfb-run not found (Debian package xvfb; ./setup.sh installs it): the GUI checks need a virtual display")
	return [xvfb, '-a', '-s', '-screen 0 1280x1024x24', 'yade', '-x'] + arguments


def render(scene, picture, prefix, folder):
	command = underXvfb([RENDER, scene, '--out', picture, '--camera', 'front', '--size', '640', '480'])
	run(command, prefix, folder, os.path.splitext(os.path.basename(picture))[0])
	if not os.path.isfile(picture):
		fail("render.py wrote no %s" % picture)
	return matplotlib.image.imread(picture)[:, :, :3]


def blob(image, colour):
	"""Pixels whose colour is `colour` (saturated primaries and mixes) whatever the shading: the channels that are on
	are bright and similar, the channels that are off well below them."""
	on = [k for k in range(3) if colour[k]]
	off = [k for k in range(3) if not colour[k]]
	low = np.min(image[:, :, on], axis=2)
	high = np.max(image[:, :, off], axis=2) if off else np.zeros(image.shape[:2])
	mask = (low > 0.2) & (high < 0.45 * low) & (np.max(image[:, :, on], axis=2) - low < 0.35 * low + 0.05)
	mask[:OVERLAY[0], :OVERLAY[1]] = False  # the view's scale bar and axes
	return mask


def main():
	libDir = overlayLibDir()
	folder = tempfile.mkdtemp(prefix='checkRenderPixels')
	scene = os.path.join(folder, 'scene.yade.gz')
	with open(os.path.join(folder, 'scene.py'), 'w') as handle:
		handle.write(SCENE % (', '.join(call for _, call, _, _ in PARTICLES + YADE_DRAWN), scene))
	run(['yade', '-n', '-x', 'scene.py'], os.environ['YADE_PREFIX'], folder, 'scene')
	drawn = render(scene, os.path.join(folder, 'with.png'), os.environ['YADE_PREFIX'], folder)
	bare = render(scene, os.path.join(folder, 'without.png'), coreOnlyPrefix(libDir, folder), folder)

	centres = []
	for name, _, colour, x in PARTICLES + YADE_DRAWN:
		mask = blob(drawn, colour)
		rows, columns = np.nonzero(mask)
		print("checkRenderPixels: %-9s %5d pixels with the renderer, %5d without" % (name, mask.sum(), blob(bare, colour).sum()))
		if mask.sum() < BLOB:
			fail("%s: %d pixels of its colour, expected at least %d (pictures in %s)" % (name, mask.sum(), BLOB, folder))
		centres.append((x, columns.mean(), name))
		if name == 'elongated' and not np.ptp(columns) > 1.5 * np.ptp(rows):
			fail("the elongated particle spans %d x %d pixels: it should be about twice as wide as tall" % (np.ptp(columns), np.ptp(rows)))
		if name == 'tablet' and not 2.0 < np.ptp(columns) / np.ptp(rows) < 2.7:
			fail(
			        "the tablet spans %d x %d pixels: 0.028 m wide and 0.012 m tall (its sides 0.009 and 0.003 m) is 2.3" %
			        (np.ptp(columns), np.ptp(rows))
			)
	counts = {name: blob(drawn, colour).sum() for name, _, colour, _ in PARTICLES}
	if not 0.1 < counts["wire"] / counts["blocky"] < 0.7:
		fail("the wireframe particle covers %d pixels, the solid one %d: wire is not honoured" % (counts['wire'], counts['blocky']))
	centres = [c for c in centres if c[2] != 'wire']  # above the blocky one, same x
	order = [name for _, _, name in sorted(centres)]
	if order != [name for _, _, name in sorted(centres, key=lambda c: c[1])]:
		fail("particles appear in the wrong left-to-right order: %s" % [name for _, _, name in sorted(centres, key=lambda c: c[1])])
	for name, _, colour, _ in PARTICLES:
		if blob(bare, colour).sum() >= ABSENT:
			fail("%s appears without the renderer library: the pixels do not come from Gl1_Superellipsoid" % name)
	for name, _, colour, _ in YADE_DRAWN:
		if blob(bare, colour).sum() < BLOB:
			fail("%s (drawn by YADE itself) is missing from the picture without the renderer: the picture is broken" % name)
	print("checkRenderPixels: every particle drawn in place; super-ellipsoids absent without the renderer library")
	benchmarkSmokeRun(folder)
	shutil.rmtree(folder)


def benchmarkSmokeRun(folder):
	"""scripts/bench/bench_render.py on a tiny scene writes its JSON with a row per scene."""
	arguments = [BENCH_RENDER, '--particles', '8', '--qualities', '2,3', '--frames', '2', '--repeats', '1', '--out', 'bench']
	run(underXvfb(arguments), os.environ['YADE_PREFIX'], folder, 'bench_render')
	with open(os.path.join(folder, 'bench', 'bench_render.json'), encoding='utf-8') as handle:
		rows = json.load(handle)['rows']
	if [row['scene'] for row in rows] != ['empty', 'sphere', 'se', 'se'] or not all(row['frame'] > 0 for row in rows):
		fail("bench_render.py wrote unexpected rows: %s" % rows)
	print("checkRenderPixels: bench_render.py ran (%d scenes)" % len(rows))


if __name__ == '__main__':
	main()
