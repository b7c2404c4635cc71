// What the micro-benchmarks share: the best time per call over several passes, and the paired cost of
// poly-super-ellipsoids against ordinary ones (alternated rounds in one process, ratios per round).
#pragma once
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

namespace benchsupport {

// Best time (ns per call) of `passes` passes over all cases: robust to a busy machine.
template <class Case, class Call> double bestNsPerCall(const std::vector<Case>& cases, int passes, Call call)
{
	double best = 1e300, sink = 0;
	for (int r = 0; r < passes; ++r) {
		const auto start = std::chrono::steady_clock::now();
		for (const Case& k : cases)
			sink += call(k);
		best = std::min(best, std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - start).count());
	}
	if (sink == 12345.678) std::printf(" "); // keeps the calls from being optimised away
	return best / cases.size();
}

struct PairedCost {
	double ordinaryNs { 1e300 }, polyNs { 1e300 };             // best per call over all rounds
	double medianRatio { 0 }, lowRatio { 0 }, highRatio { 0 }; // poly / ordinary, per round
};

// Rounds that alternate a pass set over the ordinary cases and one over the poly cases, so that a change in the machine's
// speed affects both alike; the ratio of each round's bests, summarised by median and range. `call` returns a number
// that depends on the result (summed, so the calls are not optimised away).
template <class Case, class Call>
PairedCost pairedCost(const std::vector<Case>& ordinary, const std::vector<Case>& poly, Call call, int rounds = 9, int passes = 4)
{
	PairedCost          cost;
	std::vector<double> ratios;
	for (int r = 0; r < rounds; ++r) {
		const double o = bestNsPerCall(ordinary, passes, call), p = bestNsPerCall(poly, passes, call);
		cost.ordinaryNs = std::min(cost.ordinaryNs, o);
		cost.polyNs     = std::min(cost.polyNs, p);
		ratios.push_back(p / o);
	}
	std::sort(ratios.begin(), ratios.end());
	cost.medianRatio = ratios[ratios.size() / 2];
	cost.lowRatio    = ratios.front();
	cost.highRatio   = ratios.back();
	return cost;
}

inline void printPairedCost(const char* what, const PairedCost& c)
{
	std::printf(
	        "  %-14s ordinary %6.0f ns/call   poly %6.0f ns/call   poly/ordinary %.2f (rounds %.2f-%.2f)\n",
	        what,
	        c.ordinaryNs,
	        c.polyNs,
	        c.medianRatio,
	        c.lowRatio,
	        c.highRatio);
}

} // namespace benchsupport
