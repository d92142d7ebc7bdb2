#include "core/whirl_spectrum.h"

#include <cmath>
#include <complex>

#include <unsupported/Eigen/FFT>

#include "core/parameters.h"

namespace tdb {

OrbitSpectrum FullOrbitSpectrum(const TimeSeries& series, double settle_fraction, double max_abs_frequency) {
  OrbitSpectrum out;
  const std::vector<double>& t = series.Values("t");
  const std::vector<double>& x = series.Values("x");
  const std::vector<double>& y = series.Values("y");
  const std::size_t n = t.size();
  if (n < 8) return out;
  const double start = t.back() - settle_fraction * (t.back() - t.front());
  std::size_t first = 0;
  while (first + 1 < n && t[first] < start) ++first;
  const std::size_t count = n - first;
  if (count < 8) return out;
  const double dt = (t.back() - t[first]) / static_cast<double>(count - 1);

  // mean removed (the orbit's centre is not a whirl), Hann window against leakage between nearby lines
  std::complex<double> mean = 0;
  for (std::size_t i = first; i < n; ++i) mean += std::complex<double>(x[i], y[i]);
  mean /= static_cast<double>(count);
  std::vector<std::complex<double>> orbit(count), spectrum;
  double window_sum = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const double hann = 0.5 - 0.5 * std::cos(2 * kPi * static_cast<double>(i) / static_cast<double>(count - 1));
    window_sum += hann;
    orbit[i] = hann * (std::complex<double>(x[first + i], y[first + i]) - mean);
  }
  Eigen::FFT<double> fft;
  fft.fwd(spectrum, orbit);

  // line k is the whirl speed 2 pi k / (count dt), wrapped to negative (backward) above count / 2;
  // a circle of radius r at that speed gives |X_k| = r * window_sum
  out.resolution_rad_s = 2 * kPi / (static_cast<double>(count) * dt);
  const long half = static_cast<long>(count / 2);
  double strongest = -1;
  for (long k = -half + 1; k < half; ++k) {
    const double frequency = k * out.resolution_rad_s;
    if (std::abs(frequency) > max_abs_frequency) continue;
    const std::size_t index = static_cast<std::size_t>(k < 0 ? k + static_cast<long>(count) : k);
    const double amplitude = std::abs(spectrum[index]) / window_sum;
    out.frequency_rad_s.push_back(frequency);
    out.amplitude_m.push_back(amplitude);
    if (amplitude > strongest) strongest = amplitude, out.dominant_rad_s = frequency;
  }
  return out;
}

}  // namespace tdb
