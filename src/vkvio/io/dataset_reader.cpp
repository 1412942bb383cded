// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/dataset_reader.hpp"

#include <array>
#include <utility>

#include "vkvio/core/error.hpp"
#include "vkvio/io/asl_dataset_reader.hpp"
#include "vkvio/io/bag_dataset_reader.hpp"
#include "vkvio/io/dataset_files.hpp"
#include "vkvio/io/dataset_request_checks.hpp"
#include "vkvio/io/kitti_dataset_reader.hpp"

namespace vkvio::io {
namespace {

constexpr std::array<std::pair<DatasetFormat, std::string_view>, 8> kFormatNames{{
    {DatasetFormat::Auto, "auto"},
    {DatasetFormat::Euroc, "euroc"},
    {DatasetFormat::TumVi, "tumvi"},
    {DatasetFormat::Msd, "msd"},
    {DatasetFormat::KittiRaw, "kitti-raw"},
    {DatasetFormat::KittiOdometry, "kitti-odometry"},
    {DatasetFormat::Ros1Bag, "ros1-bag"},
    {DatasetFormat::Ros2Bag, "ros2-bag"},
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
      "kitti-odometry, ros1-bag, ros2-bag)",
      name);
}

std::unique_ptr<DatasetReader> open_dataset(const std::filesystem::path& root, DatasetFormat format,
                                            const BagOptions& bag_options) {
  check_dataset_request(root, format, bag_options);  // a --format or bag option that cannot apply
  if (format == DatasetFormat::Ros1Bag || format == DatasetFormat::Ros2Bag ||
      (format == DatasetFormat::Auto && is_bag_path(root))) {
    return open_bag(root, bag_options);
  }
  if (!is_directory_noexcept(root)) {
    throw make_error("{}: dataset folder not found", root.string());
  }
  switch (format) {
    case DatasetFormat::Euroc:
    case DatasetFormat::TumVi:
    case DatasetFormat::Msd: return std::make_unique<AslDatasetReader>(root, format);
    case DatasetFormat::KittiRaw:
    case DatasetFormat::KittiOdometry: return std::make_unique<KittiDatasetReader>(root, format);
    case DatasetFormat::Auto:
    case DatasetFormat::Ros1Bag:
    case DatasetFormat::Ros2Bag: break;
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
