/* fuzz_entry.c - the libFuzzer entry of one target: LLVMFuzzerTestOneInput calls FZ_ENTRY, an
 * entry point of fuzz_numeric.c or fuzz_robotics.c (fuzz_targets.h) named by the build
 * (tests/fuzz/CMakeLists.txt: -DFZ_ENTRY=fz_step for fuzz_step, and so on). Those files are
 * compiled once and linked into every target of their family. Test code only. */
#include "fuzz_targets.h"

#ifndef FZ_ENTRY
#error "FZ_ENTRY: the entry point of the target (tests/fuzz/CMakeLists.txt)"
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    return FZ_ENTRY(data, size);
}
