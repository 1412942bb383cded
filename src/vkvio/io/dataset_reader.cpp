// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/dataset_reader.hpp"

#include <array>
#include <utility>

#include "vkvio/core/error.hpp"
#include "vkvio/io/asl_dataset_reader.hpp"
#include "vkvio/io/dataset_files.hpp"
#include "vkvio/io/kitti_dataset_reader.hpp"

namespace vkvio::io {
namespace {

constexpr std::array<std::pair<DatasetFormat, std::string_view>, 6> kFormatNames{{
    {DatasetFormat::Auto, "auto"},
    {DatasetFormat::Euroc, "euroc"},
    {DatasetFormat::TumVi, "tumvi"},
    {DatasetFormat::Msd, "msd"},
    {DatasetFormat::KittiRaw, "kitti-raw"},
    {DatasetFormat::KittiOdometry, "kitti-odometry"},
}};

}  // namespace

std::string_view dataset_format_name(DatasetFormat format) {
  for (const auto& [value, name] : kFormatNames) {
    if (value == format) return name;
  }
  return "unknown";
}

DatasetFormat dataset_format_from_name(std::string_view name) {
  for (const auto& [value, known] : kFormatNames) {
    if (known == name) return value;
  }
  throw make_error(
      "dataset format '{}' is not known (expected one of: auto, euroc, tumvi, msd, kitti-raw, "
      "kitti-odometry)",
      name);
}

std::unique_ptr<DatasetReader> open_dataset(const std::filesystem::path& root, DatasetFormat format) {
  if (!is_directory_noexcept(root)) {
    throw make_error("{}: dataset folder not found", root.string());
  }
  switch (format) {
    case DatasetFormat::Euroc:
    case DatasetFormat::TumVi:
    case DatasetFormat::Msd:
      return std::make_unique<AslDatasetReader>(root, format);
    case DatasetFormat::KittiRaw:
    case DatasetFormat::KittiOdometry:
      return std::make_unique<KittiDatasetReader>(root, format);
    case DatasetFormat::Auto:
      break;
  }
  if (!find_mav0(root).empty()) return std::make_unique<AslDatasetReader>(root, DatasetFormat::Auto);
  if (is_directory_noexcept(root / "image_00"))
    return std::make_unique<KittiDatasetReader>(root, DatasetFormat::KittiRaw);
  if (is_directory_noexcept(root / "image_0")) {
    return std::make_unique<KittiDatasetReader>(root, DatasetFormat::KittiOdometry);
  }
  throw make_error(
      "{}: dataset layout not recognised (looked for mav0/ (EuRoC, TUM-VI, MSD), image_00/ (KITTI raw) "
      "and image_0/ (KITTI odometry))",
      root.string());
}

}  // namespace vkvio::io
