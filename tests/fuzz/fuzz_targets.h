/* fuzz_targets.h - the entry points of the libFuzzer targets of the numeric API, one per
 * target (tests/fuzz/CMakeLists.txt): fuzz_entry.c, compiled per target with
 * -DFZ_ENTRY=<entry point>, calls one of them from LLVMFuzzerTestOneInput. Each takes the
 * input bytes and returns 0 (an invariant that fails aborts). Test code only. */
#ifndef MSD_FUZZ_TARGETS_H
#define MSD_FUZZ_TARGETS_H

#include <stddef.h>
#include <stdint.h>

/* fuzz_numeric.c: the core API */
int fz_numeric(const uint8_t *data, size_t size);
int fz_model(const uint8_t *data, size_t size);
int fz_state(const uint8_t *data, size_t size);
int fz_diagnostics(const uint8_t *data, size_t size);
int fz_derivatives(const uint8_t *data, size_t size);
int fz_step(const uint8_t *data, size_t size);

/* fuzz_robotics.c: msd_robotics.h */
int fz_robotics(const uint8_t *data, size_t size);
int fz_kinematics(const uint8_t *data, size_t size);
int fz_jacobian(const uint8_t *data, size_t size);
int fz_mass_derivative(const uint8_t *data, size_t size);
int fz_coriolis(const uint8_t *data, size_t size);
int fz_inverse_dynamics(const uint8_t *data, size_t size);
int fz_linearize(const uint8_t *data, size_t size);
int fz_second_order(const uint8_t *data, size_t size);
int fz_matrix(const uint8_t *data, size_t size);

#endif /* MSD_FUZZ_TARGETS_H */
