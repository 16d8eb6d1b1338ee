#pragma once
// Threads kept from one parallel loop to the next. A panel batch of 7
// stiffened panels takes about 2 ms on two cores; starting a thread for it
// each time cost 40-60 us, and each new thread began with empty per-thread
// caches (the stiffened search's skin parts and work vectors, docs/panel.md).
#include <cstddef>
#include <functional>

namespace flexmdo {

/// Runs `work` on the calling thread and on threads - 1 threads of a
/// process-wide pool, at once, and returns when every call has returned.
/// Each call of `work` takes its share of the job itself (an atomic counter
/// of items, say), so a call that starts late finds less or nothing left.
/// Several jobs may run at once (the two concepts of a study, a service's
/// concurrent requests): the pool starts a thread when none is idle, up to
/// threads - 1 a job, and a call not started when the caller's own has
/// returned is withdrawn, so no job waits behind another's. `work` must not
/// throw. threads in [1, 256].
void parallel_run(int threads, const std::function<void()>& work);

/// Threads the pool holds (idle or working), for tests.
std::size_t pool_threads();

}  // namespace flexmdo
