// Micro-benchmark of ellipticalHertz: ns per call over random curvature pairs (B/A log-uniform in [1, 1e8]), depths
// and widths (the flat-face bound acting in part of the calls), and the one-off cost of building the table.
#include "HertzContact.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace sqmath;

namespace {

struct Input {
	double k1, k2, depth, width1, width2;
};

double secondsSince(std::chrono::steady_clock::time_point start) { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); }

} // namespace

int main()
{
	auto         start = std::chrono::steady_clock::now();
	const double first = ellipticalHertz(1, 2, 1e-6, 1, 1).forceRadius;
	std::printf("first call (builds the table): %.2f ms\n", 1e3 * secondsSince(start));

	std::mt19937                           rng(7);
	std::uniform_real_distribution<double> unit(0, 1);
	std::vector<Input>                     inputs(4096);
	int                                    bounded = 0;
	for (Input& in : inputs) {
		in.k1     = std::pow(10.0, -4 + 5 * unit(rng)); // 1e-4 to 10 1/m
		in.k2     = in.k1 * std::pow(1e8, unit(rng));
		in.depth  = std::pow(10.0, -7 - 2 * unit(rng)); // 1 to 100 nm
		in.width1 = unit(rng) < 0.5 ? 1e-3 : INFINITY;  // the bound acts where depth/width1^2 (1e-3 to 0.1) > k1
		in.width2 = 1e-2;
		bounded += in.depth / (in.width1 * in.width1) > in.k1;
	}
	std::printf("flat-face bound active in %.0f %% of the inputs\n", 100.0 * bounded / inputs.size());
	const int repeats = 2000;
	double    sum     = first;
	start             = std::chrono::steady_clock::now();
	for (int r = 0; r < repeats; ++r)
		for (const Input& in : inputs) {
			const HertzRadii h = ellipticalHertz(in.k1, in.k2, in.depth, in.width1, in.width2);
			sum += h.forceRadius + h.contactRadius + h.axisRatio;
		}
	const double seconds = secondsSince(start);
	std::printf("ellipticalHertz: %.1f ns/call (%zu inputs x %d, checksum %.6g)\n", 1e9 * seconds / (inputs.size() * repeats), inputs.size(), repeats, sum);
}
