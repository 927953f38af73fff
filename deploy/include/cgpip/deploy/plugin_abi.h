/* The C ABI of a cgpip filter plugin, version 2 (version 1 had no endpoint: every mask was the global threshold).
 *
 * `cgpip deploy` compiles an exported filter (<Name>Filter.hpp/.cpp and cgpip_ops.hpp) together with a generated
 * wrapper into a shared library. The library exports exactly one symbol with default visibility:
 *
 *     extern "C" const cgpip_plugin_v2* cgpip_plugin(void);
 *
 * It returns a pointer to a static, immutable table that lives as long as the library is loaded. A host reads
 * abi_version (always the first member, whatever the version) before anything else, and uses the table only when
 * abi_version == CGPIP_PLUGIN_ABI_VERSION and struct_size >= sizeof(cgpip_plugin_v2). Later versions may append
 * members; they never reorder or change the ones below, and bump abi_version when they change meaning.
 *
 * Plain C types only, and no C++ exception crosses the boundary: every entry point catches everything and reports
 * it through its return value and the error buffer. The entry points are reentrant (the generated filters are pure
 * static functions), so one table may be used from several threads at once.
 *
 * This file is the one definition of the ABI: cgpip embeds its text and writes it next to the wrapper it compiles,
 * so host and plugin are built from the same declarations.
 */
#ifndef CGPIP_PLUGIN_ABI_H
#define CGPIP_PLUGIN_ABI_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

#define CGPIP_PLUGIN_ABI_VERSION 2u
#define CGPIP_PLUGIN_ENTRY_SYMBOL "cgpip_plugin"

/* How a detector's output becomes its mask (the genome's endpoint, cgpip/genome/endpoint.hpp). */
#define CGPIP_PLUGIN_ENDPOINT_THRESHOLD 0 /* output > threshold, one constant for every image */
#define CGPIP_PLUGIN_ENDPOINT_OTSU 1      /* the output saturated to 8 bit > Otsu's threshold of that image */
#define CGPIP_PLUGIN_ENDPOINT_ADAPTIVE 2  /* the output saturated to 8 bit > its local mean - offset */
/* A vote of detectors (cgpip train --vote), each with its own endpoint: a pixel is the object where enough of them
 * mark it. threshold, inverted, block_radius and offset are 0: no one constant describes it. */
#define CGPIP_PLUGIN_ENDPOINT_VOTE 3

/* Return values of the entry points. */
#define CGPIP_PLUGIN_OK 0
#define CGPIP_PLUGIN_BAD_ARGUMENT 1 /* a null pointer, a size or channel count it cannot take */
#define CGPIP_PLUGIN_FAILED 2       /* the filter threw (OpenCV error, bad planes); the message says what */

typedef struct cgpip_plugin_v2 {
  unsigned abi_version; /* CGPIP_PLUGIN_ABI_VERSION */
  unsigned struct_size; /* sizeof(cgpip_plugin_v2) as the plugin was compiled */
  const char* name;     /* the filter's class, e.g. "BlueCupFilter" */
  const char* built_by; /* e.g. "cgpip deploy 0.1.0" */
  int plane_count;      /* planes the program reads: 7 colour planes (run() takes frames) or one per layer */
  unsigned used_planes; /* bit k set when the program reads plane k */
  int binary;           /* 1: the output is a mask (0/255); 0: a filtered image (output saturated to 0..255) */
  int inverted;         /* binary only: the foreground is the complement of what the endpoint marks (<=, not >) */
  double threshold;     /* binary, endpoint CGPIP_PLUGIN_ENDPOINT_THRESHOLD only: the threshold compiled in */

  /* Runs the filter on an 8-bit frame: channels 3 (BGR), 1 (grey) or 4 (BGRA); `stride` bytes between rows.
   * Writes width x height bytes to `out`, `out_stride` bytes between rows. Only for plane_count == 7; otherwise it
   * returns CGPIP_PLUGIN_BAD_ARGUMENT. On failure it writes a NUL-terminated message of at most error_size bytes
   * to `error` (when error is not null) and leaves `out` undefined. */
  int (*run)(const unsigned char* pixels, int width, int height, int channels, size_t stride, unsigned char* out,
             size_t out_stride, char* error, size_t error_size);

  /* Runs the filter on `count` (== plane_count) float planes of width x height, each with `stride` bytes between
   * rows; planes the program does not read (see used_planes) may be null. Output and errors as for run(). */
  int (*run_planes)(const float* const* planes, int count, int width, int height, size_t stride, unsigned char* out,
                    size_t out_stride, char* error, size_t error_size);

  /* Since version 2. Binary only: the endpoint the filter was compiled with, CGPIP_PLUGIN_ENDPOINT_*, and for
   * CGPIP_PLUGIN_ENDPOINT_ADAPTIVE its genes: the mean is over (2 * block_radius + 1)^2 pixels, minus offset. */
  int endpoint;
  int block_radius;
  int offset;
} cgpip_plugin_v2;

typedef const cgpip_plugin_v2* (*cgpip_plugin_entry_fn)(void);

#ifdef __cplusplus
}
#endif

#endif /* CGPIP_PLUGIN_ABI_H */
