#pragma once
// A fixed pool of worker threads taking tasks 0..n-1 in order from a shared counter.
#include <cstddef>
#include <functional>

namespace hexmpc::batch {

/// Runs task(i) for every i < n on min(jobs, n) threads (jobs 0 means 1) and waits for all.
/// The first exception a task throws is rethrown after the others have finished; no new task
/// starts once one has thrown.
void parallel_for(std::size_t n, unsigned jobs, const std::function<void(std::size_t)>& task);

/// The default --jobs: the hardware threads, at least 1.
unsigned default_jobs();

}  // namespace hexmpc::batch
