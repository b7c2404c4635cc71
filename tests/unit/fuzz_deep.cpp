// Fuzz of cold solves of deep overlaps (issue 27, item 5): random blocky pairs whose extents along a random direction
// overlap by 0.1 to 0.5 of the smallest half-length, half of them placed on the centre line, half with the support
// points meeting (randomDeepPair), each solved without a warm start and compared with the brute-force reference
// (DeepestPointReference.hpp). Pairs that the reference finds apart are drawn again. Prints the counts, the scatter
// of the correct results and the wrong ones.
// Usage: fuzz_deep [pairs=10000] [seed=1] [tolerance=1e-6] [maxFraction=0.5]
#include "DeepestPointReference.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>

using namespace deepref;

int main(int argc, char** argv)
{
	const int    n         = argc > 1 ? std::atoi(argv[1]) : 10000;
	const int    seed      = argc > 2 ? std::atoi(argv[2]) : 1;
	const double tolerance = argc > 3 ? std::atof(argv[3]) : 1e-6;
	const double maxFraction = argc > 4 ? std::atof(argv[4]) : 0.5;
	std::mt19937 rng(seed);
	int          flagged = 0, wrong = 0;
	double       worstCorrect = 0, lowest = 0; // largest excess within tolerance; most negative (the reference beaten)
	std::vector<double> excesses;
	double              solverSeconds = 0;
	int                 apart = 0;
	for (int k = 0; k < n; ++k) {
		const RandomPair pair  = randomDeepPair(rng, k % 2 == 0, 0.1, maxFraction);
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
		if (!c.contact.converged) {
			++flagged;
			std::printf("flagged  #%d s = (%.3g, %.3g) (%.3g, %.3g) overlap %.3f\n", k, pair.s1.s1, pair.s1.s2, pair.s2.s1, pair.s2.s2, pair.overlapFraction);
			continue;
		}
		lowest = std::min(lowest, std::min(c.excess1, c.excess2));
		if (c.excess() > tolerance) {
			++wrong;
			std::printf(
			        "wrong    #%d s = (%.3g, %.3g) (%.3g, %.3g) overlap %.3f: gauge of point1 in 2 %.4f (reference %.4f), of point2 in 1 %.4f (reference %.4f)\n",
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
			continue;
		}
		worstCorrect = std::max(worstCorrect, c.excess());
		excesses.push_back(c.excess());
	}
	std::sort(excesses.begin(), excesses.end());
	const auto quantile = [&](double q) { return excesses.empty() ? 0.0 : excesses[size_t(q * (excesses.size() - 1))]; };
	std::printf("overlapping pairs %d (seed %d; %d more drawn were apart)\n", n, seed, apart);
	std::printf("flagged (converged = false) %d\n", flagged);
	std::printf("wrong depths (gauge in the other body above the reference's by > %g) %d\n", tolerance, wrong);
	std::printf(
	        "excess of the correct results: median %.2e, 99%% %.2e, max %.2e; lowest excess (solver below the reference) %.2e\n",
	        quantile(0.5),
	        quantile(0.99),
	        worstCorrect,
	        lowest);
	std::printf("cold solves %.1f us per pair\n", 1e6 * solverSeconds / n);
	return wrong > 0;
}
