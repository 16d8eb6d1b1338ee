#include "flexmdo/util/memory.hpp"

#include <malloc.h>

namespace flexmdo {

void keep_freed_memory() {
  // Setting either threshold also turns off glibc's dynamic adjustment of both.
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

void release_freed_memory() { malloc_trim(0); }

}  // namespace flexmdo
