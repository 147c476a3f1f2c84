// The acquisition pass: where is a spot in a whole frame, and how large is it,
// before any detector is sized for it. Frames of any size (64x64 to 4k), any
// bit depth, spots from ~1 px to several hundred px across, a uniform or
// slowly varying background, hot pixels.
//
//  1. pixel noise from neighbour differences, background plane from tile
//     medians (vision/beam_moments.h);
//  2. a scale-space candidate search: the frame and its 2x, 4x, ... binned
//     levels (the first halving drops each 2x2 block's brightest pixel, so hot
//     pixels never add up on coarse levels), each scored with the
//     hot-pixel-proof min(p, p right, p below) minus the background; a
//     level-c pixel averages c^2 pixels, so its noise is
//     sqrt(noise^2 / c^2 + r^2), r the background model's own scatter, which
//     does not average away. The best SNR over all
//     levels picks the candidate (a matched filter over box sizes: a spot of
//     sigma s scores best near c ~ 2 s; a hot pixel never);
//  3. the spot's scale from its half-maximum region on the winning level (4-
//     connected, grown from the brightest pixel; a Gaussian's has area
//     2 pi ln2 sigma^2), on a coarser level while the region fills its
//     window; the centre is that region's excess-weighted centroid. Robust
//     where full second moments are not: far pixels, where a fraction of an
//     ADU of background error dominates second moments, do not enter.
//  4. the background plane refitted outside the beam.
//  5. a candidate whose 5x5 core has more than max_peak_fraction of its
//     excess in 4 pixels is a hot-pixel cluster, not a spot.
// Found when that SNR reaches detect_sigmas (false-detection rate on
// spot-free frames: tests/vision/acquisition_test.cc).
#pragma once

#include "beamguide/vision/beam_moments.h"
#include "beamguide/vision/image_frame.h"

namespace beamguide::vision {

struct AcquisitionParams {
  double detect_sigmas = 6.0;      // the best level's SNR must reach this
  int background_tiles = 16;       // tiles per side for the background (at least 4 px each)
  double max_peak_fraction = 0.85; // above: a hot pixel cluster (as DetectionParams)
  bool find_second = false;        // also look for the best candidate away from the spot
};

struct SpotAcquisition {
  bool found = false;
  double u_px = 0.0, v_px = 0.0;  // centroid of the half-maximum region, frame pixels
  // Gaussian-equivalent scale from the half-maximum area (of a core clipped at
  // full scale: its apparent size, wider than the beam's sigma; the size a
  // window must take)
  double sigma_px = 0.0;
  double snr = 0.0;               // best level's SNR (the detection statistic)
  // with find_second: the strongest candidate outside +-3 FWHM of the spot, as
  // a fraction of the spot's SNR on the same level (the largest over the levels
  // where the spot scores at least half its best)
  double second_ratio = 0.0;
  int level = 1;                  // bin factor of the winning level
  double noise_adu = 0.0;         // per-pixel noise of the frame
  double peak_adu = 0.0;          // brightest raw pixel within 3 sigma of the centre
  BackgroundPlane background;     // fitted outside the beam
};

SpotAcquisition AcquireSpot(const ImageFrame& frame, const AcquisitionParams& params = {});

}  // namespace beamguide::vision
