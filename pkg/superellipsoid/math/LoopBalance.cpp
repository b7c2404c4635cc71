#include "LoopBalance.hpp"
#include <algorithm>

namespace sqmath {

bool firstPieceOverloaded(long inFirstPiece, long costly, int threads, double tolerance)
{
	constexpr long enoughToTell = 200; // below that, a few contacts more or less move the share by > 1 %
	if (threads < 2 || costly < enoughToTell || !(tolerance >= 0)) return false;
	return double(inFirstPiece) > costly * (1.0 / threads + tolerance);
}

std::size_t firstPieceSize(std::size_t n, int threads) { return threads < 1 ? n : (n + threads - 1) / threads; }

std::vector<std::size_t> interleavedBlockOrder(std::size_t n, std::size_t blocks)
{
	blocks = std::max<std::size_t>(1, std::min(blocks, n));
	std::vector<std::size_t> order;
	order.reserve(n);
	auto append = [&](std::size_t block) {
		const std::size_t begin = block * n / blocks, end = (block + 1) * n / blocks;
		for (std::size_t i = begin; i < end; ++i)
			order.push_back(i);
	};
	for (std::size_t front = 0, back = blocks; front < back;) {
		append(front++);
		if (front < back) append(--back);
	}
	return order;
}

} // namespace sqmath
