// SPDX-License-Identifier: BSD-3-Clause
// What a command line asks of a dataset, checked before it is opened: a --format that does not
// fit what the path is (a ROS 2 bag folder with --format ros1-bag, a .bag with --format euroc),
// bag options (--topics, --stamps bag) for something that is not a bag, a topic given twice; and,
// once a bag's messages are read, header stamps that go backwards within a topic. Each is an error
// naming the path, the option and what the path looks like, instead of an option silently ignored
// or a message about something else ("dataset folder not found").
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "vkvio/io/bag_options.hpp"
#include "vkvio/io/dataset_reader.hpp"

namespace vkvio::io {

/// "a ROS 1 bag file", "a ROS 2 bag folder (metadata.yaml)", "a dataset folder", "a file", ...
[[nodiscard]] std::string describe_dataset_path(const std::filesystem::path& path);

/// Throws vkvio::Error when `format` or `options` cannot apply to `root`.
void check_dataset_request(const std::filesystem::path& root, DatasetFormat format, const BagOptions& options);

/// Throws naming the bag, the topic and both stamps at the first message whose stamp is before
/// the previous one's (file order) and not a repeat of an earlier stamp. `header_stamps`: the stamps are header.stamp
/// (--stamps bag then suggested).
void check_stamps_in_order(const std::string& bag, const std::string& topic, const std::vector<int64_t>& stamps_ns,
                           bool header_stamps);

}  // namespace vkvio::io
