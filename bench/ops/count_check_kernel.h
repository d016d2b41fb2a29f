/* count_check_kernel.h - the kernel of the operation-count check (count_check_kernel.c). */
#ifndef COUNT_CHECK_KERNEL_H
#define COUNT_CHECK_KERNEL_H

struct count_check_out {
    double m[3][2];
    double r;
    float f;
};

double count_check_kernel(const double *x, const double *y, int n, double scale,
                          struct count_check_out *o);
double count_check_kernel_planted(const double *x, const double *y, int n, double scale,
                                  struct count_check_out *o);

#endif
