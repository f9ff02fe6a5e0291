#pragma once
// Independent work items spread over the machine's cores (imaging's fits, scans and template
// searches): each item writes only its own slots, so results do not depend on the threads.

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <thread>
#include <vector>

namespace evar::imaging {

// Worker threads for `n` independent fits: one per core, at most n. (Until session 6 only
// from 12 fits on: short-lived threads' malloc arenas once made the next view's filters
// fault their multi-MB buffers in again, wire map 30 -> 120 ms. detect_stents keeps its
// wire map per thread between views since, and with threads for every device the rendered
// 1024² tube's ring fit takes 75 ms instead of 130, its wire map still 30 ms; the same
// observations on all 50 phantom cases.)
inline std::size_t worker_count(std::size_t n) {
  if (n < 2) return 1;
  return std::max<std::size_t>(1, std::min<std::size_t>(n, std::thread::hardware_concurrency()));
}

// f(k, worker) for k in [0, n), on worker_count(n) threads (rings are fitted independently;
// each writes only its own slots, so the result does not depend on the threads). `worker`
// indexes scratch buffers the caller allocated beforehand: large buffers allocated in
// short-lived threads made the next view's filters fault their pages in again.
//
// Called from inside another for_each_index's f it runs inline on the calling thread
// (worker 0): the outer loop already has every core busy, and a ring's search parallelises
// its descents (search_once) only where it runs alone (a refit, the one loose ring of a
// second pass).
inline bool& inside_parallel_region() {
  thread_local bool inside = false;
  return inside;
}

template <class F>
void for_each_index(std::size_t n, F&& f) {
  const std::size_t threads = worker_count(n);
  if (threads <= 1 || inside_parallel_region()) {
    for (std::size_t k = 0; k < n; ++k) f(k, std::size_t{0});
    return;
  }
  std::atomic<std::size_t> next{0};
  auto work = [&](std::size_t worker) {
    inside_parallel_region() = true;
    for (std::size_t k = next++; k < n; k = next++) f(k, worker);
    inside_parallel_region() = false;
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& t : pool) t.join();
}

}  // namespace evar::imaging
