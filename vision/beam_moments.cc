#include "beamguide/vision/beam_moments.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace beamguide::vision {

namespace {

double Median(std::vector<double>& values) {
  if (values.empty()) return 0.0;
  const auto mid = values.begin() + static_cast<long>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return *mid;
}

template <class T>
double NoiseT(const cv::Mat& m) {
  // about 32 rows, about 64 differences each
  thread_local std::vector<double> diffs;
  diffs.clear();
  const int row_step = std::max(1, m.rows / 32);
  const int col_step = std::max(1, (m.cols - 1) / 64);
  for (int y = 0; y < m.rows; y += row_step) {
    const T* p = m.ptr<T>(y);
    for (int x = 0; x + 1 < m.cols; x += col_step) diffs.push_back(std::fabs(double(p[x + 1]) - double(p[x])));
  }
  thread_local std::vector<double> work;
  work = diffs;
  const double mad = Median(work);
  // the RMS of the differences inside a robust range: on integer data with a
  // noise below ~1 ADU the MAD itself is quantised (0 or 1)
  const double limit = 5.0 * mad / 0.6745 + 1.5;
  double s2 = 0.0;
  int n = 0;
  for (double d : diffs) {
    if (d <= limit) {
      s2 += d * d;
      ++n;
    }
  }
  const double rms = n > 0 ? std::sqrt(s2 / n / 2.0) : mad / (0.6745 * std::sqrt(2.0));
  return std::max(0.3, rms);
}

// A tile's level: the mean of its samples within 3 robust sigmas of their
// median. The median alone is biased on integer data (a background of
// 10.4 ADU has median 10), and over a large integration area a fraction of an
// ADU of background error swamps the second moments.
template <class T>
double TileLevel(const cv::Mat& m, int x0, int y0, int x1, int y1) {
  std::vector<double> s;
  const int step = std::max(1, static_cast<int>(std::sqrt(double(x1 - x0) * double(y1 - y0) / 64.0)));
  for (int y = y0; y < y1; y += step) {
    const T* p = m.ptr<T>(y);
    for (int x = x0; x < x1; x += step) s.push_back(p[x]);
  }
  std::vector<double> work = s;
  const double med = Median(work);
  for (std::size_t k = 0; k < s.size(); ++k) work[k] = std::fabs(s[k] - med);
  const double spread = std::max(1.0, 3.0 * 1.4826 * Median(work));
  double sum = 0.0;
  int n = 0;
  for (double v : s) {
    if (std::fabs(v - med) <= spread) {
      sum += v;
      ++n;
    }
  }
  return n > 0 ? sum / n : med;
}

struct Tile {
  double u, v, median;
  bool use;
};

// least squares a + gu u + gv v over the tiles in use
bool FitPlane(const std::vector<Tile>& tiles, BackgroundPlane& out) {
  double n = 0, su = 0, sv = 0, sz = 0, suu = 0, svv = 0, suv = 0, suz = 0, svz = 0;
  for (const Tile& t : tiles) {
    if (!t.use) continue;
    n += 1;
    su += t.u;
    sv += t.v;
    sz += t.median;
    suu += t.u * t.u;
    svv += t.v * t.v;
    suv += t.u * t.v;
    suz += t.u * t.median;
    svz += t.v * t.median;
  }
  if (n < 1) return false;
  if (n < 4) {  // too few for a slope: a constant
    out.a_adu = sz / n;
    out.gu_adu_per_px = out.gv_adu_per_px = 0.0;
    return true;
  }
  // centred normal equations for the two slopes
  const double mu = su / n, mv = sv / n, mz = sz / n;
  const double cuu = suu / n - mu * mu, cvv = svv / n - mv * mv, cuv = suv / n - mu * mv;
  const double cuz = suz / n - mu * mz, cvz = svz / n - mv * mz;
  const double det = cuu * cvv - cuv * cuv;
  if (!(std::fabs(det) > 1e-12 * (cuu * cvv + 1e-300))) {
    out.a_adu = mz;
    out.gu_adu_per_px = out.gv_adu_per_px = 0.0;
    return true;
  }
  out.gu_adu_per_px = (cuz * cvv - cvz * cuv) / det;
  out.gv_adu_per_px = (cvz * cuu - cuz * cuv) / det;
  out.a_adu = mz - out.gu_adu_per_px * mu - out.gv_adu_per_px * mv;
  return true;
}

// 1-D linear interpolation in (x, y) pairs, constant outside
double Interp(const std::vector<double>& xs, const std::vector<double>& ys, double x) {
  if (ys.empty()) return 0.0;
  if (x <= xs.front()) return ys.front();
  if (x >= xs.back()) return ys.back();
  const auto it = std::upper_bound(xs.begin(), xs.end(), x);
  const std::size_t k = static_cast<std::size_t>(it - xs.begin());
  const double t = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
  return ys[k - 1] + t * (ys[k] - ys[k - 1]);
}

template <class T>
BackgroundPlane PlaneT(const cv::Mat& m, int tiles, double u, double v, double exclude) {
  // at most `tiles` per side, and tiles of at least 32 px (a small frame's
  // background is one plane and a few tiles; a 4k frame's stripes need the finer grid)
  const int nu = std::clamp(std::min(tiles, m.cols / 32), 1, std::max(1, m.cols / 4));
  const int nv = std::clamp(std::min(tiles, m.rows / 32), 1, std::max(1, m.rows / 4));
  std::vector<Tile> grid;
  for (int j = 0; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) {
      const int x0 = i * m.cols / nu, x1 = (i + 1) * m.cols / nu;
      const int y0 = j * m.rows / nv, y1 = (j + 1) * m.rows / nv;
      grid.push_back({0.5 * (x0 + x1 - 1), 0.5 * (y0 + y1 - 1), TileLevel<T>(m, x0, y0, x1, y1), true});
    }
  }
  // leave out the tiles near (u, v); where that would leave fewer than 4 (a
  // large beam in a small frame) the radius shrinks until 4 remain
  const double half_u = 0.5 * m.cols / nu, half_v = 0.5 * m.rows / nv;
  for (double radius = exclude; radius > 0.0; radius *= 0.8) {
    int kept = 0;
    for (Tile& t : grid) {
      const double du = std::max(0.0, std::fabs(t.u - u) - half_u), dv = std::max(0.0, std::fabs(t.v - v) - half_v);
      t.use = du * du + dv * dv >= radius * radius;
      kept += t.use;
    }
    if (kept >= std::min<int>(4, static_cast<int>(grid.size()))) break;
  }
  if (std::none_of(grid.begin(), grid.end(), [](const Tile& t) { return t.use; })) {
    for (Tile& t : grid) t.use = true;  // the spot covers the frame: the best there is
  }
  const std::vector<Tile> usable = grid;
  BackgroundPlane plane;
  FitPlane(grid, plane);
  // the plane without the tiles well above it (a spot, a reflection, a stripe)
  for (int pass = 0; pass < 3; ++pass) {
    std::vector<double> res;
    for (const Tile& t : grid) {
      if (t.use) res.push_back(std::fabs(t.median - plane.At(t.u, t.v)));
    }
    if (res.size() < 4) break;
    const double scatter = std::max(1.0, 1.4826 * Median(res));
    bool changed = false;
    for (Tile& t : grid) {
      if (t.use && t.median - plane.At(t.u, t.v) > 3.0 * scatter) {
        t.use = false;
        changed = true;
      }
    }
    if (!changed) break;
    FitPlane(grid, plane);
  }
  // median polish of the usable tiles' residuals: column and row terms
  std::vector<double> res(usable.size(), 0.0);
  for (std::size_t k = 0; k < usable.size(); ++k) res[k] = usable[k].median - plane.At(usable[k].u, usable[k].v);
  plane.col_adu.assign(static_cast<std::size_t>(nu), 0.0);
  plane.row_adu.assign(static_cast<std::size_t>(nv), 0.0);
  for (int sweep = 0; sweep < 2; ++sweep) {
    for (int i = 0; i < nu; ++i) {
      std::vector<double> c;
      for (int j = 0; j < nv; ++j) {
        const std::size_t k = static_cast<std::size_t>(j * nu + i);
        if (usable[k].use) c.push_back(res[k] - plane.row_adu[static_cast<std::size_t>(j)]);
      }
      plane.col_adu[static_cast<std::size_t>(i)] = c.size() >= 2 ? Median(c) : 0.0;
    }
    for (int j = 0; j < nv; ++j) {
      std::vector<double> r;
      for (int i = 0; i < nu; ++i) {
        const std::size_t k = static_cast<std::size_t>(j * nu + i);
        if (usable[k].use) r.push_back(res[k] - plane.col_adu[static_cast<std::size_t>(i)]);
      }
      plane.row_adu[static_cast<std::size_t>(j)] = r.size() >= 2 ? Median(r) : 0.0;
    }
  }
  // how well the model holds between tiles: the robust scatter of the used
  // tiles about it (their own noise included)
  {
    std::vector<double> dev;
    for (std::size_t k = 0; k < usable.size(); ++k) {
      if (!usable[k].use) continue;
      const int i = static_cast<int>(k) % nu, j = static_cast<int>(k) / nu;
      dev.push_back(std::fabs(res[k] - plane.col_adu[static_cast<std::size_t>(i)] - plane.row_adu[static_cast<std::size_t>(j)]));
    }
    plane.residual_adu = dev.size() >= 4 ? 1.4826 * Median(dev) : 0.0;
  }
  for (int i = 0; i < nu; ++i) plane.col_u_px.push_back(usable[static_cast<std::size_t>(i)].u);
  for (int j = 0; j < nv; ++j) plane.row_v_px.push_back(usable[static_cast<std::size_t>(j * nu)].v);
  return plane;
}

template <class T>
void AreaSums(const cv::Mat& m, const BackgroundPlane& bg, double clip, double hot, BeamMoments& r, double& s,
              double& su, double& sv, double& suu, double& svv, double& suv) {
  s = su = sv = suu = svv = suv = 0.0;
  double peak = 0.0;
  // moments about the area's centre, for numerical range
  const double cu = 0.5 * (r.x0 + r.x1), cv = 0.5 * (r.y0 + r.y1);
  for (int y = r.y0; y <= r.y1; ++y) {
    const T* p = m.ptr<T>(y);
    const double dy = y - cv;
    // the background along the row: its column part, interpolated once per row
    thread_local std::vector<double> col;
    if (y == r.y0) {
      col.resize(static_cast<std::size_t>(r.x1 - r.x0 + 1));
      for (int x = r.x0; x <= r.x1; ++x) col[static_cast<std::size_t>(x - r.x0)] = bg.At(x, r.y0) - bg.At(r.x0, r.y0);
    }
    const double row_bg = bg.At(r.x0, y);
    double rs = 0.0, rsu = 0.0, rsuu = 0.0;
    for (int x = r.x0; x <= r.x1; ++x) {
      const double raw = p[x];
      peak = std::max(peak, raw);
      const double b_here = row_bg + col[static_cast<std::size_t>(x - r.x0)];
      double e = raw - b_here;
      if (hot > 0.0 && e > hot) {
        // its neighbours' excess (a neighbour outside the frame counts as background)
        double nb_max = 0.0, nb_sum = 0.0;
        const double nb[4] = {x > 0 ? double(p[x - 1]) : b_here, x + 1 < m.cols ? double(p[x + 1]) : b_here,
                              y > 0 ? double(m.ptr<T>(y - 1)[x]) : b_here,
                              y + 1 < m.rows ? double(m.ptr<T>(y + 1)[x]) : b_here};
        for (double q : nb) {
          nb_max = std::max(nb_max, q - b_here);
          nb_sum += q - b_here;
        }
        if (nb_max < 0.2 * e) e = 0.25 * nb_sum;
      }
      if (clip > 0.0) e = std::max(0.0, e - clip);
      const double dx = x - cu;
      rs += e;
      rsu += e * dx;
      rsuu += e * dx * dx;
    }
    s += rs;
    su += rsu;
    suu += rsuu;
    sv += rs * dy;
    svv += rs * dy * dy;
    suv += rsu * dy;
  }
  r.peak_adu = peak;
  // absolute first moments; the second stay about the area's centre
  su += cu * s;
  sv += cv * s;
}

template <class T>
BeamMoments MomentsT(const cv::Mat& m, const BackgroundPlane& bg, double u, double v, double sigma,
                     const MomentOptions& o) {
  BeamMoments r;
  const bool fixed = o.fixed_diameter_px > 0.0;
  double d_u = fixed ? o.fixed_diameter_px : 4.0 * std::max(sigma, 0.5), d_v = d_u;
  for (r.iterations = 1; r.iterations <= o.max_iterations; ++r.iterations) {
    const double hu = std::max(o.min_half_px, 0.5 * o.area_factor * d_u);
    const double hv = std::max(o.min_half_px, 0.5 * o.area_factor * d_v);
    const int x0 = static_cast<int>(std::floor(u - hu)), x1 = static_cast<int>(std::ceil(u + hu));
    const int y0 = static_cast<int>(std::floor(v - hv)), y1 = static_cast<int>(std::ceil(v + hv));
    r.clipped = x0 < 0 || y0 < 0 || x1 >= m.cols || y1 >= m.rows;
    r.x0 = std::max(0, x0);
    r.y0 = std::max(0, y0);
    r.x1 = std::min(m.cols - 1, x1);
    r.y1 = std::min(m.rows - 1, y1);
    double s, su, sv, suu, svv, suv;
    AreaSums<T>(m, bg, o.noise_clip_adu, o.hot_pixel_adu, r, s, su, sv, suu, svv, suv);
    if (!(s > 0.0)) {
      r.valid = false;
      return r;
    }
    const double nu = su / s, nv = sv / s;
    const double cu = 0.5 * (r.x0 + r.x1), cv = 0.5 * (r.y0 + r.y1);
    const double ou = nu - cu, ov = nv - cv;  // centre relative to the area's centre
    r.s_uu_px2 = suu / s - ou * ou - 1.0 / 12.0;
    r.s_vv_px2 = svv / s - ov * ov - 1.0 / 12.0;
    r.s_uv_px2 = suv / s - ou * ov;
    r.energy_adu = s;
    r.valid = r.s_uu_px2 > 0.0 && r.s_vv_px2 > 0.0;
    if (!r.valid) return r;
    const double nd_u = fixed ? d_u : 4.0 * std::sqrt(r.s_uu_px2), nd_v = fixed ? d_v : 4.0 * std::sqrt(r.s_vv_px2);
    const double moved = std::max({std::fabs(nu - u), std::fabs(nv - v), std::fabs(nd_u - d_u), std::fabs(nd_v - d_v)});
    u = nu;
    v = nv;
    d_u = nd_u;
    d_v = nd_v;
    if (moved < o.tolerance_px) {
      r.converged = true;
      break;
    }
  }
  r.iterations = std::min(r.iterations, o.max_iterations);
  r.u_px = u;
  r.v_px = v;
  FinishMoments(r);
  return r;
}

}  // namespace

double BackgroundPlane::At(double u, double v) const {
  const double fu = scale * u + offset, fv = scale * v + offset;
  return a_adu + gu_adu_per_px * fu + gv_adu_per_px * fv + Interp(col_u_px, col_adu, fu) + Interp(row_v_px, row_adu, fv);
}

BackgroundPlane BackgroundPlane::AtLevel(int c) const {
  BackgroundPlane b = *this;
  b.offset = offset + scale * 0.5 * (c - 1);
  b.scale = scale * c;
  return b;
}

void FinishMoments(BeamMoments& r) {
  r.d_u_px = 4.0 * std::sqrt(std::max(0.0, r.s_uu_px2));
  r.d_v_px = 4.0 * std::sqrt(std::max(0.0, r.s_vv_px2));
  const double sum = r.s_uu_px2 + r.s_vv_px2;
  const double diff = std::sqrt((r.s_uu_px2 - r.s_vv_px2) * (r.s_uu_px2 - r.s_vv_px2) + 4.0 * r.s_uv_px2 * r.s_uv_px2);
  r.d_major_px = 2.0 * std::sqrt(2.0) * std::sqrt(std::max(0.0, sum + diff));
  r.d_minor_px = 2.0 * std::sqrt(2.0) * std::sqrt(std::max(0.0, sum - diff));
  r.orientation_rad = 0.5 * std::atan2(2.0 * r.s_uv_px2, r.s_uu_px2 - r.s_vv_px2);
}

double BeamMoments::sigma_px() const {
  const double det = s_uu_px2 * s_vv_px2 - s_uv_px2 * s_uv_px2;
  return det > 0.0 ? std::sqrt(std::sqrt(det)) : 0.0;
}

double EstimatePixelNoiseAdu(const cv::Mat& image) {
  switch (image.depth()) {
    case CV_8U: return NoiseT<std::uint8_t>(image);
    case CV_16U: return NoiseT<std::uint16_t>(image);
    default: return NoiseT<float>(image);
  }
}

BackgroundPlane FitBackgroundPlane(const cv::Mat& image, int tiles, double u_px, double v_px,
                                   double exclude_radius_px) {
  switch (image.depth()) {
    case CV_8U: return PlaneT<std::uint8_t>(image, tiles, u_px, v_px, exclude_radius_px);
    case CV_16U: return PlaneT<std::uint16_t>(image, tiles, u_px, v_px, exclude_radius_px);
    default: return PlaneT<float>(image, tiles, u_px, v_px, exclude_radius_px);
  }
}

BeamMoments Iso11146Moments(const cv::Mat& image, const BackgroundPlane& background, double u_px, double v_px,
                            double sigma_px, const MomentOptions& options) {
  switch (image.depth()) {
    case CV_8U: return MomentsT<std::uint8_t>(image, background, u_px, v_px, sigma_px, options);
    case CV_16U: return MomentsT<std::uint16_t>(image, background, u_px, v_px, sigma_px, options);
    default: return MomentsT<float>(image, background, u_px, v_px, sigma_px, options);
  }
}

}  // namespace beamguide::vision
