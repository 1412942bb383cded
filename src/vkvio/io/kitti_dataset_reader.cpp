// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/kitti_dataset_reader.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <charconv>
#include <chrono>

#include "vkvio/core/error.hpp"
#include "vkvio/core/time.hpp"
#include "vkvio/io/dataset_files.hpp"
#include "vkvio/io/png_io.hpp"
#include "vkvio/io/text_table.hpp"

namespace vkvio::io {
namespace fs = std::filesystem;

namespace {

bool parse_int(std::string_view text, int& value_out) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value_out);
  return ec == std::errc() && end == text.data() + text.size() && !text.empty();
}

/// The PNG files of one camera folder, sorted by name (KITTI names are zero-padded frame numbers).
std::vector<std::string> list_pngs(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".png" && entry.is_regular_file())
      names.push_back(entry.path().filename().string());
  }
  if (ec) throw make_error("{}: cannot list folder: {}", dir.string(), ec.message());
  std::sort(names.begin(), names.end());
  return names;
}

/// Reads one timestamp per line; returns them with their line numbers.
struct TimeList {
  std::vector<int64_t> t_ns;
  std::vector<std::size_t> line_numbers;
};

TimeList read_times(const fs::path& path, bool clock_time) {
  TimeList times;
  for_each_line(path, ',', [&](const TextLine& line) {
    int64_t t_ns = 0;
    if (clock_time) {
      if (!parse_kitti_clock_time(line.fields[0], t_ns)) line.fail("expected a time 'YYYY-MM-DD hh:mm:ss.fffffffff'");
    } else {
      // times.txt holds seconds from the start of the sequence, e.g. "1.036606e-01".
      if (line.fields.size() != 1) line.fail("expected one time in seconds");
      const double t_s = line.as_double(0);
      // Beyond 1e9 s (31 years) or below 0 is not a time from the start of a drive, and would
      // overflow the nanosecond clock or the spans computed from it.
      if (!(t_s >= 0.0 && t_s <= 1e9)) line.fail(fmt::format("time {} s is outside 0 ... 1e9 s", t_s));
      t_ns = s_to_ns(t_s);
    }
    check_strictly_increasing(line, "frame", t_ns, times.t_ns.empty() ? 0 : times.t_ns.back(),
                              times.line_numbers.empty() ? 0 : times.line_numbers.back());
    times.t_ns.push_back(t_ns);
    times.line_numbers.push_back(line.line_number);
  });
  if (times.t_ns.empty()) throw make_error("{}: has no timestamps", path.string());
  return times;
}

}  // namespace

bool parse_kitti_clock_time(std::string_view text, int64_t& t_ns_out) {
  // "2011-09-26 13:02:25.967790592": fixed positions, fraction of 1 to 9 digits.
  if (text.size() < 19 || text[4] != '-' || text[7] != '-' || text[10] != ' ' || text[13] != ':' || text[16] != ':') {
    return false;
  }
  int year = 0, month = 0, day = 0, hour = 0, minute = 0, second = 0;
  if (!parse_int(text.substr(0, 4), year) || !parse_int(text.substr(5, 2), month) ||
      !parse_int(text.substr(8, 2), day) || !parse_int(text.substr(11, 2), hour) ||
      !parse_int(text.substr(14, 2), minute) || !parse_int(text.substr(17, 2), second)) {
    return false;
  }
  int64_t fraction_ns = 0;
  if (text.size() > 19) {
    if (text[19] != '.') return false;
    const std::string_view digits = text.substr(20);
    if (digits.empty() || digits.size() > 9) return false;
    int64_t scale = 100'000'000;
    for (const char c : digits) {
      if (c < '0' || c > '9') return false;
      fraction_ns += (c - '0') * scale;
      scale /= 10;
    }
  }
  const std::chrono::year_month_day date{std::chrono::year{year}, std::chrono::month{static_cast<unsigned>(month)},
                                         std::chrono::day{static_cast<unsigned>(day)}};
  // Nanoseconds since 1970 in int64 reach 2262; a KITTI drive is from this era.
  if (!date.ok() || year < 1970 || year > 2200 || hour > 23 || minute > 59 || second > 60) return false;
  const int64_t days = std::chrono::sys_days{date}.time_since_epoch().count();
  t_ns_out = ((days * 24 + hour) * 60 + minute) * 60'000'000'000LL + second * 1'000'000'000LL + fraction_ns;
  return true;
}

KittiDatasetReader::KittiDatasetReader(const fs::path& root, DatasetFormat format) {
  VKVIO_ENSURE(format == DatasetFormat::KittiRaw || format == DatasetFormat::KittiOdometry, "format {}",
               dataset_format_name(format));
  info_.format = format;
  info_.root = root;
  const bool raw = format == DatasetFormat::KittiRaw;
  const std::vector<std::string> cameras =
      raw ? std::vector<std::string>{"image_00", "image_01"} : std::vector<std::string>{"image_0", "image_1"};
  for (const std::string& camera : cameras) {
    const fs::path dir = root / camera;
    if (!is_directory_noexcept(dir))
      throw make_error("{}: camera folder not found (KITTI {} layout)", dir.string(), raw ? "raw" : "odometry");
    // Raw drives keep images in image_0X/data/; some copies put them directly in image_0X/.
    image_dirs_.push_back(raw && is_directory_noexcept(dir / "data") ? dir / "data" : dir);
    info_.camera_names.push_back(camera);
  }
  info_.num_cameras = cameras.size();
  info_.frame_list_path = raw ? root / "image_00" / "timestamps.txt" : root / "times.txt";
  const TimeList times = read_times(info_.frame_list_path, raw);

  const std::vector<std::string> names = list_pngs(image_dirs_[0]);
  if (names.empty()) throw make_error("{}: no PNG images", image_dirs_[0].string());
  for (const std::string& name : names) {
    int number = -1;
    if (!parse_int(fs::path(name).stem().string(), number) || number < 0) {
      throw make_error("{}: file name is not a frame number (expected e.g. 0000000042.png)",
                       (image_dirs_[0] / name).string());
    }
    if (static_cast<std::size_t>(number) >= times.t_ns.size()) {
      throw make_error("{}: frame {} has no timestamp: {} has only {} lines", (image_dirs_[0] / name).string(), number,
                       info_.frame_list_path.string(), times.t_ns.size());
    }
    bool complete = true;
    for (std::size_t cam = 1; cam < image_dirs_.size() && complete; ++cam) {
      if (!is_file_noexcept(image_dirs_[cam] / name)) {
        complete = false;
        if (info_.num_dropped_frames++ == 0) info_.first_dropped_image = image_dirs_[cam] / name;
      }
    }
    if (!complete) continue;
    frame_t_ns_.push_back(times.t_ns[static_cast<std::size_t>(number)]);
    filenames_.push_back(name);
  }
  if (frame_t_ns_.empty()) {
    throw make_error("{}: none of its {} images has a partner in {} (first missing: {})", image_dirs_[0].string(),
                     names.size(), image_dirs_[1].string(), info_.first_dropped_image.string());
  }
  info_.num_frames = frame_t_ns_.size();
  for (std::size_t cam = 0; cam < info_.num_cameras; ++cam) {
    const PngSize size = read_png_size(image_path(0, cam));
    info_.resolution.emplace_back(size.width, size.height);
  }
}

fs::path KittiDatasetReader::image_path(std::size_t index, std::size_t camera) const {
  VKVIO_ENSURE(index < filenames_.size() && camera < image_dirs_.size(), "frame {} of {}, camera {} of {}", index,
               filenames_.size(), camera, image_dirs_.size());
  return image_dirs_[camera] / filenames_[index];
}

FrameSet KittiDatasetReader::load_frame(std::size_t index) const {
  VKVIO_ENSURE(index < frame_t_ns_.size(), "frame {} of {}", index, frame_t_ns_.size());
  FrameSet frame;
  frame.t_ns = frame_t_ns_[index];
  frame.frame_index = index;
  frame.images.resize(info_.num_cameras);
  tbb::parallel_for(std::size_t{0}, info_.num_cameras, [&](std::size_t cam) {
    const fs::path path = image_path(index, cam);
    frame.images[cam] = read_png_as_u16(path);
    check_frame_image_size({frame.images[cam].width(), frame.images[cam].height()}, path, info_.resolution[cam],
                           info_.camera_names[cam]);
  });
  return frame;
}

}  // namespace vkvio::io
