/* Coherence of the isotropic road surface (paper Eq. 4; docs/reference.md §4):
 * gamma(x) = 2^(1-nu)/Gamma(nu) x^nu K_nu(x), x = 2 pi n rho, nu = w/2.
 * K_1 by the polynomial approximations of Abramowitz & Stegun 9.8.3, 9.8.7,
 * 9.8.8 (|error| < 2.2e-7); any other order by the integral
 * K_nu(x) = int_0^inf exp(-x cosh t) cosh(nu t) dt (A&S 9.6.24). */
#include <math.h>

#include "wvbi/pavement.h"

/* x K_1(x), A&S 9.8.7 (x <= 2) and 9.8.8 (x > 2). */
static double x_k1(double x) {
  if (x <= 0.0) return 1.0;
  if (x <= 2.0) {
    const double t = x / 3.75, t2 = t * t;
    const double i1_over_x =
        0.5 + t2 * (0.87890594 +
                    t2 * (0.51498869 + t2 * (0.15084934 + t2 * (0.02658733 + t2 * (0.00301532 + t2 * 0.00032411)))));
    const double u = (x / 2) * (x / 2);
    return x * log(x / 2) * (x * i1_over_x) + 1.0 +
           u * (0.15443144 +
                u * (-0.67278579 + u * (-0.18156897 + u * (-0.01919402 + u * (-0.00110404 + u * -0.00004686)))));
  }
  const double v = 2.0 / x;
  const double p =
      1.25331414 +
      v * (0.23498619 + v * (-0.03655620 + v * (0.01504268 + v * (-0.00780353 + v * (0.00325614 + v * -0.00068245)))));
  return sqrt(x) * exp(-x) * p;
}

double wvbi_pavement_bessel_k(double nu, double x) {
  if (!(x > 0)) return INFINITY;
  /* The integrand falls below 1e-18 of its value at t = 0 once x (cosh t - 1) - nu t > 41. */
  double tmax = 1.0;
  while (x * (cosh(tmax) - 1.0) - nu * tmax < 41.5 && tmax < 60) tmax += 0.5;
  const int n = 1200;
  const double h = tmax / n;
  double sum = 0.5 * exp(-x);
  for (int i = 1; i <= n; i++) {
    const double t = i * h;
    sum += (i == n ? 0.5 : 1.0) * exp(-x * cosh(t)) * cosh(nu * t);
  }
  return sum * h;
}

double wvbi_pavement_gamma(double x, double waviness) {
  if (x <= 0.0) return 1.0;
  if (x > 40.0) return 0.0; /* gamma(40) < 1e-16 */
  if (fabs(waviness - 2.0) < 1e-12) return x_k1(x);
  const double nu = waviness / 2.0;
  return pow(2.0, 1.0 - nu) / tgamma(nu) * pow(x, nu) * wvbi_pavement_bessel_k(nu, x);
}

double wvbi_pavement_class_gd0(char cls) { return pow(4.0, (double)(cls - 'A' + 2)) * 1e-6; }

double wvbi_pavement_psd(double gd0, double n0, double waviness, double n) { return gd0 * pow(n / n0, -waviness); }
