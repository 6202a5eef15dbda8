#pragma once
// Independent work items spread over a few threads: each thread takes the next unclaimed
// index until none is left. For work whose result cannot depend on which thread ran an index
// (each item writes only its own outputs), so the outcome is the same for any thread count.
#include <functional>

namespace prec {

// Runs body(index, worker) for every index in [0, count), on min(workers, count) threads, the
// caller's among them; worker in [0, threads) names the thread, for per-thread scratch. The
// first exception stops the claiming of new indices and is rethrown once every thread has
// finished. workers <= 1 runs everything on the caller's thread, in index order.
void parallelFor(int count, int workers, const std::function<void(int index, int worker)>& body);

}  // namespace prec
