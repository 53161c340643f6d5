#include "htetro_host/metrics.hpp"

#include <cmath>

namespace htetro::host {

double RmsAccumulator::rms() const {
  return n_ == 0 ? 0.0 : std::sqrt(sum_sq_ / static_cast<double>(n_));
}

}  // namespace htetro::host
