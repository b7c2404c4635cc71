"""Shape error of the multi-sphere approximation of the paper's spheroids (You & Zhao 2018).

Spheroids with half-lengths (1, 1, alpha): alpha < 1 oblate, alpha > 1 prolate (symmetry axis z). Runs with
plain Python 3 and numpy (no YADE): ``/usr/bin/python3 scripts/multisphere_table.py`` (about two minutes); the
package is taken from this checkout, else from PYTHONPATH.
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), '..', 'py'))
from superellipsoid.shapeerror import multisphereShapeError  # noqa: E402 (after the path of this checkout's package)

ASPECT_RATIOS = (0.5, 0.67, 1.5, 2.0, 2.5, 3.0)
SPHERE_COUNTS = (1, 3, 5, 9, 17)


def main():
	print('| alpha | N | volume error | Hausdorff / c | ellipsoid->clump / c | clump->ellipsoid / c | clump alpha |')
	print('|---:|---:|---:|---:|---:|---:|---:|')
	for alpha in ASPECT_RATIOS:
		for n in SPHERE_COUNTS:
			error = multisphereShapeError((1.0, 1.0, alpha), n)
			extents = error['halfExtents']
			print(
			        '| %.2f | %d | %+.2f %% | %.4f | %.4f | %.4f | %.3f |' % (
			                alpha, n, 100 * error['volumeError'], error['hausdorff'], error['ellipsoidToClump'], error['clumpToEllipsoid'],
			                extents[2] / extents[0]
			        ),
			        flush=True
			)
	print('\nc: smallest half-length; volume error precision about %.0e (quadrature of the ellipsoid itself).' % error['volumePrecision'])


if __name__ == '__main__':
	main()
