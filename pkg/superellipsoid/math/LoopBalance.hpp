// Work balance of an OpenMP loop with YADE's guided schedule over the interaction container (plain C++).
//
// A guided schedule hands the first ceil(n / threads) iterations to one thread in one piece. The container keeps
// long-lived interactions (mostly contacts, the costly ones) at its front and appends new ones (mostly potential pairs,
// cheap) at its end, so in a flowing bed that first piece holds more than its share of the contacts and one thread
// works while the others wait: with two threads, 61 % of the contacts in the first half caps the loop's speed-up at 1.64.
#pragma once
#include <cstddef>
#include <vector>

namespace sqmath {

// Whether the first piece of a guided schedule over `threads` threads held too many of the loop's costly iterations:
// `inFirstPiece` of `costly`, more than 1/threads + tolerance of them (only with enough of them to tell; never for a
// negative or NaN tolerance).
bool firstPieceOverloaded(long inFirstPiece, long costly, int threads, double tolerance);

// The first piece of a guided schedule of `n` iterations over `threads` threads: ceil(n / threads).
std::size_t firstPieceSize(std::size_t n, int threads);

// A new order of `n` items in `blocks` contiguous blocks, taken alternately from the front and the back
// (0, last, 1, last - 1, ...): each block keeps its items in order (memory locality), and any trend of cost along the
// old order is spread evenly along the new one. Element i of the result is the old index of the item placed at i.
std::vector<std::size_t> interleavedBlockOrder(std::size_t n, std::size_t blocks);

} // namespace sqmath
