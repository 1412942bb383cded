// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/vio_estimator.hpp"

#include "vkvio/backend/sqrt_vio_estimator.hpp"

namespace vkvio::backend {

std::unique_ptr<VioEstimator> make_vio_estimator(const BackendConfig& config, const camera::Calibration& calib) {
  if (config.use_double) return std::make_unique<SqrtVioEstimator<double>>(config, calib);
  return std::make_unique<SqrtVioEstimator<float>>(config, calib);
}

}  // namespace vkvio::backend
