#pragma once
// Evaluation allocates and frees frame-sized images at a high rate (a 320x240 float image is 300 KiB). By default
// glibc serves blocks that large by mmap and hands freed memory at the top of the heap back to the kernel, so each
// new image is faulted in and zeroed page by page again: `perf` put 22% of an island's time in the kernel's page
// fault and clear_page on the reference workload, and with the node cache off that halved the throughput.
// Keeping freed memory in the heap, where the next image reuses it, removes that. It is process-wide, so programs
// call it (cgpip's main, the benchmarks), not the libraries. The memory kept is at most the process's peak.

namespace cgpip {

// Sets glibc's mmap threshold to 32 MiB (its maximum; a 1280x960 float image is 4.7 MiB) and its trim threshold
// to 256 MiB. Not calling it leaves glibc's defaults, which benchmarks measure beside it.
void keep_freed_image_memory();

}  // namespace cgpip
