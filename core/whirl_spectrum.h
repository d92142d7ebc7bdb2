// The full spectrum of the orbit of the journal centre over the settle window (docs/MODEL.md §8): the complex FFT of
// x + i y, positive frequencies forward whirl (with the spin), negative backward. One drop's column of the
// paper's waterfall (Figure 7).
#ifndef TDB_CORE_WHIRL_SPECTRUM_H_
#define TDB_CORE_WHIRL_SPECTRUM_H_

#include <vector>

#include "core/time_series.h"

namespace tdb {

struct OrbitSpectrum {
  std::vector<double> frequency_rad_s;  // [rad/s] signed whirl speed of each line, ascending
  std::vector<double> amplitude_m;      // [m] orbit radius carried by that whirl speed (single-sided)
  double resolution_rad_s = 0;          // [rad/s] line spacing, 2 pi / window length
  // [rad/s] the whirl speed of the strongest line (the settled whirl speed as the waterfall shows it)
  double dominant_rad_s = 0;
};

// Spectrum of x + i y (mean removed, Hann window, amplitude-corrected) over the last `settle_fraction` of the
// series, keeping the lines with |frequency| <= max_abs_frequency [rad/s]. Needs channels t, x, y on a uniform
// grid; an empty spectrum when the window holds fewer than 8 samples.
OrbitSpectrum FullOrbitSpectrum(const TimeSeries& series, double settle_fraction, double max_abs_frequency);

}  // namespace tdb

#endif  // TDB_CORE_WHIRL_SPECTRUM_H_
