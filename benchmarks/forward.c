/* Eqs 1-10 of Brach & Han (2001) for scalar parameters, as a plain compiled loop: the
 * reference that bench_core.py compares numpy's throw_distance against. Same equations as
 * core/pedthrow/_kernel.py for an upward launch on a flat or downhill road. */
#include <math.h>

void throw_distance_loop(const double *v, double *out, long n, double k, double sn,
                         double cs, double g_sp, double g_cp, double two_gh_cp, double mu,
                         double two_g_forward, double x1, double slope, double v1,
                         double v2) {
    for (long i = 0; i < n; i++) {
        double v_p0 = k * v[i];
        double a = v_p0 * sn;
        double W = sqrt(a * a + two_gh_cp);
        double t = (a + W) / g_cp;
        double along = v_p0 * cs;
        double R = (along - 0.5 * g_sp * t) * t;
        double vx = along - g_sp * t;
        double vxp = vx - mu * W;
        if (vxp < 0) vxp = 0;
        double s = vxp * vxp / two_g_forward;
        double vc = v[i] < v1 ? v1 : (v[i] > v2 ? v2 : v[i]);
        out[i] = x1 + slope * (vc - v1) + R + s;
    }
}
