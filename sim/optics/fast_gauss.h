// Fast standard-normal CDF and density for the renderers: cubic Hermite
// interpolation of exact values (std::erfc) on a grid of 1/64 over [-9, 9];
// absolute error below 1e-9, about 2-3 ns a call. Outside the grid the CDF is
// 0 or 1 and the density 0 (both below 1e-18 there).
#pragma once

namespace beamguide::sim {

double NormalCdf(double z);  // Phi(z)
double NormalPdf(double z);  // phi(z)

// Probability and mean of a standard normal over [a, b] (a <= b):
// mass = Phi(b) - Phi(a), mean = (phi(a) - phi(b)) / mass (the midpoint when mass < 1e-7).
struct NormalInterval {
  double mass = 0.0;
  double mean = 0.0;
};
NormalInterval NormalOver(double a, double b);

}  // namespace beamguide::sim
