// Fuzz of cold solves of deep overlaps (issue 27, item 5), each solved without a warm start and compared with the
// brute-force reference (DeepestPointReference.hpp); pairs where no point of body 1's surface is inside body 2 (apart,
// or body 2 inside body 1) are drawn again.
//  - `pairs` random blocky pairs whose extents along a random direction overlap by 0.1 to maxFraction of the smallest
//    half-length, half of them placed on the centre line, half with the support points meeting (randomDeepPair);
//  - pairs / 5 with a centre just outside the other body (randomPairCentreNearSurface), the deepest unflagged cases.
// Prints the counts, the scatter of the correct results and each wrong or flagged case; flagged results (converged =
// false, which the YADE adapter replaces by its fallback) are compared too, to show what reading them would give.
// Usage: fuzz_deep [pairs=10000] [seed=1] [tolerance=1e-9] [maxFraction=0.5]
#include "DeepestPointReference.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>

using namespace deepref;

namespace {

void printCase(const char* what, int k, const RandomPair& pair, const Comparison& c)
{
	std::printf(
	        "%-8s #%d s = (%.3g, %.3g) (%.3g, %.3g) overlap %.3f: gauge of point1 in 2 %.4f (reference %.4f), of point2 in 1 %.4f (reference %.4f)\n",
	        what,
	        k,
	        pair.s1.s1,
	        pair.s1.s2,
	        pair.s2.s1,
	        pair.s2.s2,
	        pair.overlapFraction,
	        c.reference1.gauge + c.excess1,
	        c.reference1.gauge,
	        c.reference2.gauge + c.excess2,
	        c.reference2.gauge);
}

// Cold solves of n overlapping pairs drawn by `draw`, against the reference; prints the counts.
template <class Draw> void run(const char* title, int n, double tolerance, Draw draw)
{
	int                 apart = 0, flagged = 0, flaggedOff = 0, wrong = 0;
	double              lowest = 0, solverSeconds = 0; // lowest: most negative excess (the solver beating the reference)
	std::vector<double> excesses;                      // of the correct results
	for (int k = 0; k < n; ++k) {
		const RandomPair   pair    = draw(k);
		const auto         start   = std::chrono::steady_clock::now();
		const ContactPoint contact = coldSolve(pair);
		const double       seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
		const Comparison   c       = compare(pair, contact);
		if (c.reference1.gauge >= 1) {
			++apart;
			--k;
			continue;
		}
		solverSeconds += seconds;
		if (!contact.converged) {
			++flagged;
			flaggedOff += c.excess() > tolerance;
			printCase("flagged", k, pair, c);
			continue;
		}
		lowest = std::min({ lowest, c.excess1, c.excess2 });
		if (c.excess() > tolerance) {
			++wrong;
			printCase("wrong", k, pair, c);
		} else
			excesses.push_back(c.excess());
	}
	std::sort(excesses.begin(), excesses.end());
	const auto quantile = [&](double q) { return excesses.empty() ? 0.0 : excesses[size_t(q * (excesses.size() - 1))]; };
	std::printf("%s: %d overlapping pairs (%d more drawn were apart or contained)\n", title, n, apart);
	std::printf("  flagged (converged = false) %d, of which %d with points off the reference by > %g\n", flagged, flaggedOff, tolerance);
	std::printf("  wrong depths (converged, gauge in the other body above the reference's by > %g) %d\n", tolerance, wrong);
	std::printf(
	        "  excess of the correct results: median %.2e, 99%% %.2e, max %.2e; lowest (solver below the reference) %.2e\n",
	        quantile(0.5),
	        quantile(0.99),
	        excesses.empty() ? 0.0 : excesses.back(),
	        lowest);
	std::printf("  cold solves %.1f us per pair\n", 1e6 * solverSeconds / n);
	if (wrong) std::exit(1);
}

} // namespace

int main(int argc, char** argv)
{
	const int    n           = argc > 1 ? std::atoi(argv[1]) : 10000;
	const int    seed        = argc > 2 ? std::atoi(argv[2]) : 1;
	const double tolerance   = argc > 3 ? std::atof(argv[3]) : 1e-9;
	const double maxFraction = argc > 4 ? std::atof(argv[4]) : 0.5;
	std::mt19937 rng(seed);
	std::printf("seed %d, extents overlapping by 0.1 to %g of the smallest half-length\n", seed, maxFraction);
	run("extents overlapping", n, tolerance, [&](int k) { return randomDeepPair(rng, k % 2 == 0, 0.1, maxFraction); });
	run("a centre just outside the other body", n / 5, tolerance, [&](int k) { return randomPairCentreNearSurface(rng, k % 2 == 0); });
	return 0;
}
