// SPDX-License-Identifier: BSD-3-Clause
// Consistency checks between a dataset and what is used with it.
#pragma once

#include <string_view>

#include "vkvio/camera/calibration.hpp"
#include "vkvio/io/dataset_reader.hpp"

namespace vkvio::io {

/// Throws vkvio::Error when the dataset and the calibration disagree: camera count ("dataset D has
/// 2 cameras, calibration C has 1") or a camera's resolution (naming the dataset's image file).
/// Calibration resolutions of 0×0 mean "unknown" and are not checked.
void check_against_calibration(const DatasetReader& reader, const camera::Calibration& calibration,
                               std::string_view calibration_name = "calibration");

/// Reads the PNG header of every image of every frame (no decoding) and throws naming the first
/// file whose size differs from its camera's first frame. Costs a file open per image.
void check_all_image_sizes(const DatasetReader& reader);

}  // namespace vkvio::io
