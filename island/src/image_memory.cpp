#include "cgpip/island/image_memory.hpp"

#include <malloc.h>

namespace cgpip {

void keep_freed_image_memory() {
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
}

}  // namespace cgpip
