/* msd_ops.h - arithmetic of the kernels, countable.
 *
 * The kernels write their floating-point arithmetic as MUL/ADD/SUB/DIV/SQRT. In the normal
 * build these are the plain operators. The benchmark's instrumented build (bench/, never the
 * installed library) defines MSD_COUNT_OPS and supplies the counters, so that operation counts
 * are counted from the same source that is timed, and both builds compute the same bits. */
#ifndef MSD_OPS_H
#define MSD_OPS_H

#ifdef MSD_COUNT_OPS
/* Counters provided by the instrumented program (bench/ops_count.c), one set per thread. */
extern _Thread_local unsigned long long msd_count_mul, msd_count_add, msd_count_div,
    msd_count_sqrt;
static inline double msd_op_mul(double a, double b) { ++msd_count_mul; return a * b; }
static inline double msd_op_add(double a, double b) { ++msd_count_add; return a + b; }
static inline double msd_op_sub(double a, double b) { ++msd_count_add; return a - b; }
static inline double msd_op_div(double a, double b) { ++msd_count_div; return a / b; }
static inline double msd_op_sqrt(double a) { ++msd_count_sqrt; return sqrt(a); }
#define MUL(a, b) msd_op_mul((a), (b))
#define ADD(a, b) msd_op_add((a), (b))
#define SUB(a, b) msd_op_sub((a), (b))
#define DIV(a, b) msd_op_div((a), (b))
#define SQRT(a) msd_op_sqrt(a)
#else
#define MUL(a, b) ((a) * (b))
#define ADD(a, b) ((a) + (b))
#define SUB(a, b) ((a) - (b))
#define DIV(a, b) ((a) / (b))
#define SQRT(a) sqrt(a)
#endif

#endif /* MSD_OPS_H */
