// ISO 11146-1/-3 second-moment beam centre and widths, and the robust frame
// statistics every adaptive step needs (background plane, pixel noise).
//
// ISO 11146: with E(x, y) the background-corrected irradiance,
//   centre  u = sum x E / sum E,  v = sum y E / sum E
//   widths  s_uu = sum (x-u)^2 E / sum E (likewise s_vv, s_uv), minus 1/12 px^2
//           for the pixel's own extent;
//   D4sigma diameters d_major/minor = 2 sqrt(2) sqrt(s_uu + s_vv +- sqrt((s_uu - s_vv)^2 + 4 s_uv^2)),
//   orientation of the major axis 0.5 atan2(2 s_uv, s_uu - s_vv) from +u toward +v,
//   ellipticity d_minor / d_major.
// The integration area is a rectangle of three times the beam diameters
// (half-widths 1.5 d_u, 1.5 d_v), centred on the current centre and iterated
// from a start until the centre and widths settle. The background plane is fitted
// to the frame outside the spot (tile medians with the tiles near the spot and
// the outlying ones left out), so a uniform or slowly varying background is
// removed before the moments are taken (ISO 11146-3 "background correction").
// Every function takes CV_8UC1, CV_16UC1 or CV_32FC1 images.
#pragma once

#include <opencv2/core/mat.hpp>

#include <vector>

namespace beamguide::vision {

// The background under a spot, ADU:
//   b(u, v) = a + gu u + gv v + col(u) + row(v),
// a plane (gradients) plus a separable residual on the tile grid, linear
// between tile centres (stripes and bands of scattered light along a column
// or a row, which a plane cannot follow). The residual comes from a median
// polish of the tile levels, so tiles under the beam take the value of their
// row and column. Coordinates may be those of a binned level: frame pixel =
// scale x + offset.
struct BackgroundPlane {
  double a_adu = 0.0;
  double gu_adu_per_px = 0.0;
  double gv_adu_per_px = 0.0;
  std::vector<double> col_adu, col_u_px;  // residual per tile column, at the columns' centres
  std::vector<double> row_adu, row_v_px;
  double scale = 1.0, offset = 0.0;
  // robust scatter of the tile levels about the model, ADU: how far the
  // model can be off over a region (it does not average down with area)
  double residual_adu = 0.0;

  double At(double u, double v) const;
  // The same background in the coordinates of a level binned by c (pixel j
  // covers frame pixels c j .. c j + c - 1).
  BackgroundPlane AtLevel(int c) const;
};

// Robust per-pixel noise (ADU rms) from neighbour differences over a sample of
// rows: MAD of p(x+1, y) - p(x, y), / (sqrt(2) 0.6745). Blind to a smooth
// background and to a spot much wider than a pixel; never below 0.3 ADU
// (quantisation).
double EstimatePixelNoiseAdu(const cv::Mat& image);

// The background fitted to tile levels (tiles x tiles over the frame), leaving
// out the tiles within `exclude_radius_px` of (u, v) (negative: none): a plane
// fitted with tiles far above it left out (the spot, a reflection), then a
// median polish of all used tiles' residuals into column and row terms.
BackgroundPlane FitBackgroundPlane(const cv::Mat& image, int tiles, double u_px = 0.0, double v_px = 0.0,
                                   double exclude_radius_px = -1.0);

struct BeamMoments {
  bool valid = false;        // positive energy, and the widths are positive
  bool converged = false;
  bool clipped = false;      // the integration area left the frame
  int iterations = 0;
  double u_px = 0.0, v_px = 0.0;
  double s_uu_px2 = 0.0, s_vv_px2 = 0.0, s_uv_px2 = 0.0;  // second moments (pixel extent removed)
  double d_major_px = 0.0, d_minor_px = 0.0;  // D4sigma diameters along the principal axes
  double d_u_px = 0.0, d_v_px = 0.0;          // D4sigma along u and v: 4 sqrt(s_uu), 4 sqrt(s_vv)
  double orientation_rad = 0.0;
  double energy_adu = 0.0;   // background-corrected sum over the integration area
  double peak_adu = 0.0;     // brightest pixel in the area (raw)
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;  // last integration area (inclusive)

  double sigma_px() const;  // geometric-mean Gaussian sigma, sqrt(sqrt(s_uu s_vv - s_uv^2))
  double ellipticity() const { return d_major_px > 0.0 ? d_minor_px / d_major_px : 0.0; }
};

struct MomentOptions {
  double area_factor = 3.0;   // integration area: area_factor times the D4sigma diameters
  int max_iterations = 20;
  double tolerance_px = 0.01; // stop when centre and diameters move less than this
  double min_half_px = 3.0;   // smallest half-width of the area
  // > 0: the area keeps the size of this diameter and only the centre
  // iterates (a fallback where the full iteration runs away on a background
  // that is not flat enough)
  double fixed_diameter_px = 0.0;
  // > 0: ISO 11146-3's approximation method: pixels contribute
  // max(0, p - background - noise_clip_adu) (noise_clip = nT times the pixel
  // noise, 2 <= nT <= 4), which keeps the iteration from growing on the
  // background's noise; 0: the statistical method, negative values kept
  double noise_clip_adu = 0.0;
  // > 0: a pixel this far above the background whose 4 neighbours all stay
  // below a fifth of its excess is a hot pixel (an optical spot, sigma >= 0.7
  // px, lights its neighbours to a third of its peak) and counts as the mean
  // of its neighbours
  double hot_pixel_adu = 0.0;
};

// Sets the diameters and the orientation from the second moments.
void FinishMoments(BeamMoments& m);

// Iterates the ISO 11146 moments from a start centre and Gaussian sigma.
BeamMoments Iso11146Moments(const cv::Mat& image, const BackgroundPlane& background, double u_px, double v_px,
                            double sigma_px, const MomentOptions& options = {});

}  // namespace beamguide::vision
