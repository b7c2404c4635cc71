// Unit tests of the interaction loop's balance: the overload test of a guided schedule's first piece, and the
// interleaved block order that spreads a trend of cost evenly.
#include "LoopBalance.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>

using namespace sqmath;

namespace {

// Cost of the first piece of a guided schedule over `threads` threads, as a share of the total, for costs in `order`.
double firstPieceShare(const std::vector<double>& cost, const std::vector<std::size_t>& order, int threads)
{
	const std::size_t piece = firstPieceSize(order.size(), threads);
	double            first = 0, total = 0;
	for (std::size_t i = 0; i < order.size(); ++i) {
		total += cost[order[i]];
		if (i < piece) first += cost[order[i]];
	}
	return first / total;
}

// A flowing bed's container: contacts (cost 1) in the first 60 % at a density falling from 0.5 to 0.2, potential
// pairs (cost 0.05) everywhere; seen on 1 000 ellipsoids: 61 % of the contacts in the first half.
std::vector<double> frontLoaded(std::size_t n)
{
	std::vector<double> cost(n, 0.05);
	for (std::size_t i = 0; i < n; ++i) {
		const double x = double(i) / n, density = x < 0.6 ? 0.5 - 0.5 * x : 0;
		if (double((i * 7919) % 1000) / 1000 < density) cost[i] = 1;
	}
	return cost;
}

} // namespace

TEST(Balance, FirstPieceIsTheCeilingShare)
{
	EXPECT_EQ(firstPieceSize(10, 2), 5u);
	EXPECT_EQ(firstPieceSize(11, 2), 6u);
	EXPECT_EQ(firstPieceSize(11, 4), 3u);
	EXPECT_EQ(firstPieceSize(11, 1), 11u);
}

TEST(Balance, OverloadNeedsThreadsEnoughContactsAndAnExcess)
{
	EXPECT_FALSE(firstPieceOverloaded(900, 1000, 1, 0.02)); // one thread: nothing to balance
	EXPECT_FALSE(firstPieceOverloaded(90, 100, 2, 0.02));   // too few to tell
	EXPECT_FALSE(firstPieceOverloaded(515, 1000, 2, 0.02)); // within the tolerance
	EXPECT_TRUE(firstPieceOverloaded(530, 1000, 2, 0.02));
	EXPECT_TRUE(firstPieceOverloaded(300, 1000, 4, 0.02));
	EXPECT_FALSE(firstPieceOverloaded(260, 1000, 4, 0.02));
	EXPECT_FALSE(firstPieceOverloaded(900, 1000, 2, -0.1)); // switched off
	EXPECT_FALSE(firstPieceOverloaded(900, 1000, 2, std::nan("")));
}

TEST(Balance, InterleavedOrderIsAPermutationOfContiguousBlocks)
{
	for (std::size_t n : { 0u, 1u, 7u, 64u, 1000u, 15067u })
		for (std::size_t blocks : { 1u, 3u, 64u, 5000u }) {
			const auto order = interleavedBlockOrder(n, blocks);
			ASSERT_EQ(order.size(), n);
			std::vector<std::size_t> sorted(order);
			std::sort(sorted.begin(), sorted.end());
			for (std::size_t i = 0; i < n; ++i)
				ASSERT_EQ(sorted[i], i) << "n " << n << " blocks " << blocks;
			std::size_t jumps = 0; // places where the next item is not the old next one: block boundaries only
			for (std::size_t i = 1; i < n; ++i)
				jumps += order[i] != order[i - 1] + 1;
			EXPECT_LE(jumps + 1, std::max<std::size_t>(1, std::min(n, blocks))) << "n " << n << " blocks " << blocks;
		}
	const std::vector<std::size_t> expected { 0, 1, 6, 7, 2, 3, 4, 5 };
	EXPECT_EQ(interleavedBlockOrder(8, 4), expected);
}

TEST(Balance, InterleavedOrderBalancesAFrontLoadedContainer)
{
	const std::size_t        n    = 15000;
	const auto               cost = frontLoaded(n);
	std::vector<std::size_t> identity(n);
	std::iota(identity.begin(), identity.end(), 0);
	const auto balanced = interleavedBlockOrder(n, 64);
	for (int threads : { 2, 4, 8 }) {
		const double before = firstPieceShare(cost, identity, threads), after = firstPieceShare(cost, balanced, threads);
		EXPECT_GT(before, 1.0 / threads + 0.1) << threads << " threads";            // the case to mend
		EXPECT_NEAR(after, 1.0 / threads, 0.25 / threads) << threads << " threads"; // near the fair share
	}
}
