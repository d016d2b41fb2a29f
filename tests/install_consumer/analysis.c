/* An installed-library user of the design-time analysis (msd::analysis, msd-analysis.pc): the
 * eigenvalues of the undamped oscillator x'' = -4 x, +-2i, by msd_eigenvalues. Exits 0 when
 * they come out so to round-off. */
#include <msd.h>
#include <msd_robotics.h>
#include <math.h>
#include <stdio.h>

int main(void)
{
    const double A[2][2] = {{0.0, 1.0}, {-4.0, 0.0}};
    double re[2], im[2];
    if (msd_eigenvalues(&A[0][0], 2, 2, re, im) != MSD_OK) {
        fprintf(stderr, "analysis consumer: msd_eigenvalues failed\n");
        return 1;
    }
    if (fabs(re[0]) > 1e-12 || fabs(re[1]) > 1e-12 || fabs(fabs(im[0]) - 2.0) > 1e-12 ||
        fabs(im[0] + im[1]) > 1e-12) {
        fprintf(stderr, "analysis consumer: eigenvalues %g%+gi, %g%+gi (want +-2i)\n", re[0], im[0],
                re[1], im[1]);
        return 1;
    }
    printf("analysis consumer ok: eigenvalues %+gi, %+gi\n", im[0], im[1]);
    return 0;
}
