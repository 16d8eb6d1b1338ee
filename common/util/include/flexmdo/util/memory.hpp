#pragma once
// How a flexmdo process asks glibc for memory.

namespace flexmdo {

/// Serves blocks up to 256 MiB from the heap and keeps freed memory in the
/// process (up to 512 MiB above the heap's top), instead of glibc's default
/// of mapping each large block fresh and giving it back when freed. An
/// analysis that allocates and frees the same large matrices call after
/// call (a gust's states and loads, 1 to 5 MB each) then reuses pages
/// instead of faulting in and zeroing new ones: the example's loads
/// analysis takes 0.13 s instead of 0.22 s, with the same peak memory
/// (docs/loads.md, "Cost"). Every service main and benchmark calls it first.
void keep_freed_memory();

/// Gives the freed memory every thread's heap keeps back to the system
/// (malloc_trim): for a thread whose work is done, so that what its heap
/// kept does not add to what the others' keep (a study's concept loops,
/// each on its own thread, docs/orchestrator.md).
void release_freed_memory();

}  // namespace flexmdo
