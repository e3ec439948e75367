/* contact.c: Newton on the contact forces (see contact.h). */
#include "solve/contact.h"

#include <math.h>
#include <string.h>

int eeh_small_solve(int n, double *J, double *b)
{
    for (int c = 0; c < n; c++) {
        int piv = c;
        for (int r = c + 1; r < n; r++)
            if (fabs(J[r * n + c]) > fabs(J[piv * n + c])) piv = r;
        if (J[piv * n + c] == 0.0) return -1;
        if (piv != c) {
            for (int k = 0; k < n; k++) {
                double t = J[c * n + k];
                J[c * n + k] = J[piv * n + k];
                J[piv * n + k] = t;
            }
            double t = b[c];
            b[c] = b[piv];
            b[piv] = t;
        }
        for (int r = c + 1; r < n; r++) {
            double f = J[r * n + c] / J[c * n + c];
            for (int k = c; k < n; k++) J[r * n + k] -= f * J[c * n + k];
            b[r] -= f * b[c];
        }
    }
    for (int r = n - 1; r >= 0; r--) {
        double s = b[r];
        for (int k = r + 1; k < n; k++) s -= J[r * n + k] * b[k];
        b[r] = s / J[r * n + r];
    }
    return 0;
}

int eeh_contact_solve(const eeh_model *m, const eeh_cgeom *g, const double *ub, const double *F, double *P,
                      double *k)
{
    const int nw = m->n_wheels;
    int any_dof = 0;
    for (int i = 0; i < nw; i++) {
        if (m->wheel[i].dof == EEH_NONE) {
            P[i] = m->wheel[i].load;
            k[i] = 0;
        } else {
            any_dof = 1;
        }
    }
    if (!any_dof) return 0;
    const double tol = 1e-10 * (m->P0 > 0 ? m->P0 : 1.0);
    for (int it = 0; it < 50; it++) {
        double R[4], J[16], maxr = 0;
        for (int i = 0; i < nw; i++) {
            if (m->wheel[i].dof == EEH_NONE) {
                R[i] = 0;
                for (int j = 0; j < nw; j++) J[i * nw + j] = (i == j);
                continue;
            }
            double d = -ub[i] - g[i].r;
            for (int j = 0; j < nw; j++) d -= F[i * nw + j] * P[j];
            double f = eeh_contact_force(m, d, &k[i]);
            R[i] = P[i] - f;
            for (int j = 0; j < nw; j++) J[i * nw + j] = (i == j) + k[i] * F[i * nw + j];
            if (fabs(R[i]) > maxr) maxr = fabs(R[i]);
        }
        if (maxr <= tol) return 0;
        if (eeh_small_solve(nw, J, R) != 0) return -1;
        for (int i = 0; i < nw; i++) P[i] -= R[i];
        if (!(fabs(P[0]) < 1e12)) return -1;
    }
    return -1;
}
