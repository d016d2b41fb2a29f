/* nutation_damper.c - the NEWEUL note's spin-stabilised satellite (seed 002, Fig. 2): a base
 * spinning at 2 rad/s about its major axis with a pendulum nutation damper on a spring and
 * damper hinge (examples/nutation_damper_model.h). msd_second_order_form gives M, D, G, K of the
 * note's Eq. (19) about the steady spin; its eigenvalues give the nutation modes. A nonlinear
 * simulation from a 0.1 rad/s transverse rate then shows the nutation angle decaying as the
 * slowest mode predicts. Also: the same damper on a minor-axis spinner is unstable.
 * CSV on stdout: t, nutation angle (deg, base z axis to the angular momentum), the slowest
 * mode's envelope (deg), base rates w_x, w_y (rad/s), hinge angle (deg).
 * Summary on stderr. Plot: examples/plots/nutation_damper.gp. */
#include "msd_robotics.h"
#include "nutation_damper_model.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

static const double DEG = 57.29577951308232; /* 180 / pi */

static void check(msd_status st, const char *what)
{
    if (st != MSD_OK) {
        fprintf(stderr, "%s failed: %s\n", what, msd_status_str(st));
        exit(1);
    }
}

/* The damped oscillatory modes (Im > 0, Re < 0) of the linearisation; returns how many. */
static int damped_modes(const msd_second_order *so, double *re, double *im, int *mode)
{
    double r[MSD_EIG_MAX], i[MSD_EIG_MAX];
    check(msd_second_order_eigenvalues(so, r, i), "eigenvalues");
    int n = 0;
    for (int k = 0; k < 2 * so->f; ++k) {
        re[k] = r[k];
        im[k] = i[k];
        if (i[k] > 0.0 && r[k] < -1e-9 * hypot(r[k], i[k])) {
            mode[n++] = k;
        }
    }
    return n;
}

/* Angle (deg) between the base z axis and the inertial angular momentum. */
static double nutation_deg(const msd_model *m, const msd_state *s)
{
    double h[3], R[3][3];
    check(msd_momentum_inertial(m, s, NULL, h), "momentum");
    const double *q = s->q_base;
    /* third column of R(q), inertial <- base: the base z axis */
    R[0][2] = 2.0 * (q[1] * q[3] + q[0] * q[2]);
    R[1][2] = 2.0 * (q[2] * q[3] - q[0] * q[1]);
    R[2][2] = q[0] * q[0] - q[1] * q[1] - q[2] * q[2] + q[3] * q[3];
    const double hn = sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]);
    const double c = (R[0][2] * h[0] + R[1][2] * h[1] + R[2][2] * h[2]) / hn;
    return acos(fmin(1.0, fmax(-1.0, c))) * DEG;
}

int main(void)
{
    static msd_model m;
    static msd_state s;
    static msd_second_order so;
    static msd_work w;
    const nutation_satellite *p = &nutation_default;
    check(nutation_build(p, &m), "model");
    check(nutation_state(p, &m, 0.0, &s), "state");
    check(msd_second_order_form(&m, &s, NULL, &so), "second-order form");

    fprintf(stderr, "NEWEUL satellite: IX1 %.0f IY1 %.0f IZ1 %.0f kg m^2, pendulum IX2 %.1f, "
                    "C1 %.1f N m/rad, D1 %.2f N m s/rad, spin %.1f rad/s\n",
            p->IX1, p->IY1, p->IZ1, p->IX2, p->C1, p->D1, p->OM);
    fprintf(stderr, "y = [PHI TET spin DEL]; M, D + G, K (note's Eq. 19, M3 = 0):\n");
    for (int i = 0; i < so.f; ++i) {
        fprintf(stderr, "  ");
        for (int j = 0; j < so.f; ++j) {
            fprintf(stderr, " %8.3f", so.M[i][j]);
        }
        fprintf(stderr, "  |");
        for (int j = 0; j < so.f; ++j) {
            fprintf(stderr, " %8.3f", so.D[i][j] + so.G[i][j]);
        }
        fprintf(stderr, "  |");
        for (int j = 0; j < so.f; ++j) {
            fprintf(stderr, " %8.3f", so.K[i][j]);
        }
        fprintf(stderr, "\n");
    }
    double re[MSD_EIG_MAX], im[MSD_EIG_MAX];
    int mode[MSD_EIG_MAX];
    const int nm = damped_modes(&so, re, im, mode);
    double slow = -INFINITY;
    for (int k = 0; k < nm; ++k) {
        const double sr = re[mode[k]], si = im[mode[k]];
        fprintf(stderr, "mode %.6f %+.6f i: %.4f rad/s, damping ratio %.4f, time constant %.2f s\n",
                sr, si, si, -sr / hypot(sr, si), -1.0 / sr);
        slow = fmax(slow, sr);
    }

    /* nonlinear response from a transverse rate */
    const double dt = 0.01, t_end = 120.0, dwx = 0.1;
    check(nutation_state(p, &m, dwx, &s), "state");
    const double a0 = nutation_deg(&m, &s);
    printf("t,nutation_deg,envelope_deg,w_x,w_y,hinge_deg\n");
    /* the decay of the nutation angle fitted from its peaks over the last 60 s */
    double prev2 = 0.0, prev1 = 0.0, sx = 0.0, sy = 0.0, sxx = 0.0, sxy = 0.0;
    int peaks = 0;
    const int steps = (int)(t_end / dt + 0.5);
    for (int i = 0; i <= steps; ++i) {
        msd_rates v;
        check(msd_rates_get(&m, &s, &w, &v), "rates");
        const double a = nutation_deg(&m, &s), t = i * dt;
        if (i % 10 == 0) {
            printf("%.2f,%.6f,%.6f,%.8f,%.8f,%.6f\n", t, a, a0 * exp(slow * t), v.w_base[0],
                   v.w_base[1], s.theta[0] * DEG);
        }
        if (i >= 2 && prev1 > prev2 && prev1 >= a && t - dt > t_end - 60.0) {
            const double x = t - dt, y = log(prev1);
            sx += x;
            sy += y;
            sxx += x * x;
            sxy += x * y;
            ++peaks;
        }
        prev2 = prev1;
        prev1 = a;
        if (i < steps) {
            check(msd_step(&m, &s, NULL, dt, NULL, &w, NULL), "step");
        }
    }
    const double fit = (peaks * sxy - sx * sy) / (peaks * sxx - sx * sx);
    fprintf(stderr, "nutation angle %.3f deg at t = 0, %.2e deg at t = %.0f s; decay rate fitted "
                    "from %d peaks of the last 60 s %.5f 1/s, slowest mode of the linearisation "
                    "%.5f 1/s\n",
            a0, prev1, t_end, peaks, fit, slow);

    /* the same damper on a minor-axis spinner: the energy sink destabilises it */
    nutation_satellite minor = *p;
    minor.IZ1 = 60.0;
    check(nutation_build(&minor, &m), "model");
    check(nutation_state(&minor, &m, 0.0, &s), "state");
    check(msd_second_order_form(&m, &s, NULL, &so), "second-order form");
    double grow = -INFINITY, largest = 0.0;
    double mr[MSD_EIG_MAX], mi[MSD_EIG_MAX];
    check(msd_second_order_eigenvalues(&so, mr, mi), "eigenvalues");
    for (int k = 0; k < 2 * so.f; ++k) {
        grow = fmax(grow, mr[k]);
        largest = fmax(largest, hypot(mr[k], mi[k]));
    }
    /* a real part above the eigenvalues' round-off (the spin-tilt pair sits on the axis) */
    fprintf(stderr, "minor-axis spinner (IZ1 = 60 kg m^2), same damper: largest real part %+.3e "
                    "1/s (%s)\n",
            grow, grow > 1e-9 * largest ? "unstable" : "stable");
    return 0;
}
