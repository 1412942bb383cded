// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/bag_dataset_reader.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>

#include <unistd.h>

#include "vkvio/core/error.hpp"
#include "vkvio/io/bag_images.hpp"
#include "vkvio/io/dataset_files.hpp"
#include "vkvio/io/dataset_request_checks.hpp"
#include "vkvio/io/mcap_file.hpp"
#include "vkvio/io/ros1_bag_file.hpp"
#include "vkvio/io/ros2_bag_db.hpp"

namespace vkvio::io {
namespace fs = std::filesystem;

namespace {

// Text read from the file (an encoding name), fit for a one-line message: control bytes as \xNN.
std::string printable(const std::string& text) {
  std::string out;
  for (const unsigned char c : text) {
    if (c < 0x20 || c == 0x7f) {
      out += fmt::format("\\x{:02x}", c);
    } else {
      out += static_cast<char>(c);
    }
  }
  return out;
}

std::string list_topics(const std::vector<BagTopic>& topics) {
  if (topics.empty()) return "the bag has no topic";
  std::vector<std::string> names;
  for (const BagTopic& t : topics) names.push_back(fmt::format("{} ({})", t.name, t.type));
  std::sort(names.begin(), names.end());
  return "topics in the bag: " + fmt::format("{}", fmt::join(names, ", "));
}

/// What the scan keeps of one topic.
struct TopicData {
  std::vector<std::pair<int64_t, BagMessageRef>> images;  ///< stamp, where
  std::vector<ImuSample> imu;
  std::string bad_encoding;  ///< the first raw encoding not handled
  std::size_t undecodable = 0;
  std::string first_undecodable;
};

/// A percentage on one stderr line while the bag is read, when stderr is a terminal.
class ProgressLine {
 public:
  explicit ProgressLine(std::string bag) : bag_(std::move(bag)), enabled_(isatty(STDERR_FILENO) != 0) {}
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;
  ~ProgressLine() {
    if (shown_ >= 0) std::fprintf(stderr, "\n");
  }
  void update(uint64_t done, uint64_t total) {
    if (!enabled_) return;
    const int percent = total == 0 ? 100 : static_cast<int>(done * 100 / total);
    if (percent == shown_) return;
    shown_ = percent;
    std::fprintf(stderr, "\r%s: reading %d%%", bag_.c_str(), percent);
  }

 private:
  std::string bag_;
  bool enabled_;
  int shown_ = -1;
};

}  // namespace

BagStamps bag_stamps_from_name(std::string_view name) {
  if (name == "header") return BagStamps::Header;
  if (name == "bag") return BagStamps::Bag;
  throw make_error("stamps '{}' is not known (expected header or bag)", name);
}

bool is_bag_path(const fs::path& path) {
  const std::string ext = path.extension().string();
  if (ext == ".bag" || ext == ".mcap" || ext == ".db3") return true;
  return is_directory_noexcept(path) && is_file_noexcept(path / "metadata.yaml");
}

void BagDatasetReader::warn(const std::string& message) const { emit_warning(options_.on_warning, message); }

BagDatasetReader::BagDatasetReader(std::unique_ptr<BagSource> source, DatasetFormat format, BagOptions options)
    : source_(std::move(source)), options_(std::move(options)) {
  const std::string& bag = source_->name();
  const std::set<std::string> given(options_.topics.begin(), options_.topics.end());
  std::map<std::size_t, TopicData> data;
  const auto wanted = [&](std::size_t topic) {
    const BagTopic& t = source_->topics()[topic];
    if (!given.empty() && given.count(t.name) == 0) return false;
    return ros_message_kind(t.type) != RosMessageKind::Other;
  };
  auto progress_line = std::make_unique<ProgressLine>(bag);
  const RosWireFormat wire = source_->wire_format();
  const bool header_stamps = options_.stamps == BagStamps::Header;
  const BagScanResult scan = source_->scan(
      wanted,
      [&](const BagMessage& m) {
        const BagTopic& topic = source_->topics()[m.topic];
        TopicData& d = data[m.topic];
        const std::string where = fmt::format("{}: {} message at bag time {} ns", bag, topic.name, m.receive_t_ns);
        try {
          switch (ros_message_kind(topic.type)) {
            case RosMessageKind::Imu: {
              const RosImuMessage imu = decode_ros_imu(m.bytes, wire, where);
              d.imu.push_back({header_stamps ? imu.header_t_ns : m.receive_t_ns, imu.gyro_rad_s, imu.accel_m_s2});
              break;
            }
            case RosMessageKind::Image: {
              const RosImageMessage image = decode_ros_image(m.bytes, wire, where);
              if (d.bad_encoding.empty() && !is_handled_image_encoding(image.encoding)) d.bad_encoding = image.encoding;
              d.images.emplace_back(header_stamps ? image.header_t_ns : m.receive_t_ns, m.ref);
              break;
            }
            case RosMessageKind::CompressedImage: {
              const int64_t stamp = decode_ros_header_stamp_ns(m.bytes, wire, where);
              d.images.emplace_back(header_stamps ? stamp : m.receive_t_ns, m.ref);
              break;
            }
            case RosMessageKind::Other: break;
          }
        } catch (const Error& e) {
          if (d.undecodable++ == 0) d.first_undecodable = e.what();
        }
      },
      [&](uint64_t done, uint64_t total) {
        if (options_.on_progress) {
          options_.on_progress(done, total);
        } else {
          progress_line->update(done, total);
        }
      });
  progress_line.reset();  // ends the line before any warning
  const std::vector<BagTopic>& topics = source_->topics();
  if (!scan.complete) {
    stopped_reason_ = scan.stopped_reason;
    info_.notes.push_back("read stopped early: " + stopped_reason_);
    warn(fmt::format("{}; using the messages before it", stopped_reason_));
  }

  // Topic selection.
  std::vector<std::size_t> imu_topics;
  std::vector<std::size_t> image_topics;
  const auto index_of = [&](const std::string& name) {
    for (std::size_t i = 0; i < topics.size(); ++i) {
      if (topics[i].name == name) return i;
    }
    throw make_error("{}: topic {} is not in the bag; {}", bag, name, list_topics(topics));
  };
  if (!options_.topics.empty()) {
    for (const std::string& name : options_.topics) {
      const std::size_t i = index_of(name);
      const RosMessageKind kind = ros_message_kind(topics[i].type);
      if (kind == RosMessageKind::Imu) {
        imu_topics.push_back(i);
      } else if (kind == RosMessageKind::Other) {
        throw make_error("{}: topic {} has type {} (expected sensor_msgs/Image, CompressedImage or Imu)", bag, name,
                         topics[i].type);
      } else {
        image_topics.push_back(i);
      }
    }
  } else {
    for (std::size_t i = 0; i < topics.size(); ++i) {
      const RosMessageKind kind = ros_message_kind(topics[i].type);
      if (kind == RosMessageKind::Imu) imu_topics.push_back(i);
      if (kind == RosMessageKind::Image || kind == RosMessageKind::CompressedImage) image_topics.push_back(i);
    }
    std::sort(image_topics.begin(), image_topics.end(),
              [&](std::size_t a, std::size_t b) { return topics[a].name < topics[b].name; });
  }
  if (imu_topics.empty()) {
    throw make_error("{}: no sensor_msgs/Imu topic{}; {}", bag, options_.topics.empty() ? "" : " among --topics",
                     list_topics(topics));
  }
  if (imu_topics.size() > 1) {
    throw make_error("{}: {} IMU topics ({}, {}, …): give the one to use with --topics", bag, imu_topics.size(),
                     topics[imu_topics[0]].name, topics[imu_topics[1]].name);
  }
  if (image_topics.empty()) {
    throw make_error("{}: no sensor_msgs/Image or CompressedImage topic{}; {}", bag,
                     options_.topics.empty() ? "" : " among --topics", list_topics(topics));
  }
  for (std::size_t i : image_topics) {
    if (!data[i].bad_encoding.empty()) {
      throw make_error("{}: topic {} has image encoding '{}', which is not handled (handled: {})", bag, topics[i].name,
                       printable(data[i].bad_encoding), handled_image_encodings());
    }
  }
  for (std::size_t i : image_topics) {
    const TopicData& d = data[i];
    if (d.undecodable > 0) {
      info_.notes.push_back(fmt::format("{}: {} messages could not be decoded and were skipped (first: {})",
                                        topics[i].name, d.undecodable, d.first_undecodable));
      warn(info_.notes.back());
    }
  }

  // IMU: in stamp order, one sample per stamp (a recorder may store a sample twice).
  imu_topic_ = topics[imu_topics[0]].name;
  {
    TopicData& d = data[imu_topics[0]];
    if (d.undecodable > 0) {
      info_.notes.push_back(fmt::format("{}: {} messages could not be decoded and were skipped (first: {})", imu_topic_,
                                        d.undecodable, d.first_undecodable));
      warn(info_.notes.back());
    }
    std::vector<int64_t> stamps(d.imu.size());
    for (std::size_t k = 0; k < d.imu.size(); ++k) stamps[k] = d.imu[k].t_ns;
    check_stamps_in_order(bag, imu_topic_, stamps, header_stamps);  // sorting would hide a clock jump
    std::stable_sort(d.imu.begin(), d.imu.end(),
                     [](const ImuSample& a, const ImuSample& b) { return a.t_ns < b.t_ns; });
    std::size_t repeated = 0;
    for (const ImuSample& s : d.imu) {
      if (!imu_.empty() && s.t_ns == imu_.back().t_ns) {
        ++repeated;
        continue;
      }
      imu_.push_back(s);
    }
    if (imu_.empty()) throw make_error("{}: IMU topic {} has no message", bag, imu_topic_);
    if (repeated > 0) {
      info_.notes.push_back(fmt::format("{}: {} samples with a repeated stamp dropped", imu_topic_, repeated));
      warn(info_.notes.back());
    }
  }

  for (std::size_t i : image_topics) {
    Camera camera;
    camera.topic = i;
    camera.kind = ros_message_kind(topics[i].type);
    std::vector<int64_t> stamps;
    for (const auto& [t_ns, ref] : data[i].images) stamps.push_back(t_ns);
    check_stamps_in_order(bag, topics[i].name, stamps, header_stamps);
    for (const auto& [t_ns, ref] : data[i].images) camera.images.push_back({t_ns, ref});
    std::stable_sort(camera.images.begin(), camera.images.end(),
                     [](const ImageEntry& a, const ImageEntry& b) { return a.t_ns < b.t_ns; });
    cameras_.push_back(std::move(camera));
    info_.camera_names.push_back(topics[i].name);
  }
  info_.format = format;
  info_.root = bag;
  info_.num_cameras = cameras_.size();
  info_.frame_list_path = bag;
  info_.imu_path = fmt::format("{} {}", bag, imu_topic_);
  pair_cameras();
  for (std::size_t cam = 0; cam < cameras_.size(); ++cam) {
    const Image16 first = decode(cam, frame_images_[0][cam]);
    info_.resolution.emplace_back(first.width(), first.height());
  }
}

void BagDatasetReader::pair_cameras() {
  const std::string& bag = source_->name();
  const std::size_t n = cameras_.size();
  unmatched_.assign(n, 0);
  std::vector<std::vector<bool>> used(n);
  for (std::size_t cam = 0; cam < n; ++cam) used[cam].assign(cameras_[cam].images.size(), false);
  const int64_t tolerance = options_.pair_tolerance_ns;
  const std::vector<ImageEntry>& reference = cameras_[0].images;
  for (std::size_t r = 0; r < reference.size(); ++r) {
    const int64_t t_ns = reference[r].t_ns;
    if (!frame_t_ns_.empty() && t_ns == frame_t_ns_.back()) continue;  // a repeated stamp: counted below
    std::vector<ImageEntry> set{reference[r]};
    std::vector<std::size_t> picked{r};
    for (std::size_t cam = 1; cam < n; ++cam) {
      const std::vector<ImageEntry>& images = cameras_[cam].images;
      // The nearest unused image: the first at or after t_ns, or the one before it.
      const auto after = std::lower_bound(images.begin(), images.end(), t_ns,
                                          [](const ImageEntry& e, int64_t t) { return e.t_ns < t; });
      std::size_t best = images.size();
      int64_t best_gap = tolerance + 1;
      const auto consider = [&](std::size_t j) {
        if (j >= images.size() || used[cam][j]) return;
        const int64_t gap = images[j].t_ns > t_ns ? images[j].t_ns - t_ns : t_ns - images[j].t_ns;
        if (gap < best_gap) {
          best_gap = gap;
          best = j;
        }
      };
      const auto a = static_cast<std::size_t>(after - images.begin());
      consider(a);
      if (a > 0) consider(a - 1);
      if (best == images.size()) break;
      set.push_back(images[best]);
      picked.push_back(best);
    }
    if (set.size() != n) continue;
    for (std::size_t cam = 0; cam < n; ++cam) used[cam][picked[cam]] = true;
    frame_t_ns_.push_back(t_ns);
    frame_images_.push_back(std::move(set));
  }
  for (std::size_t cam = 0; cam < n; ++cam) {
    unmatched_[cam] = static_cast<std::size_t>(std::count(used[cam].begin(), used[cam].end(), false));
    if (unmatched_[cam] == 0) continue;
    info_.notes.push_back(
        fmt::format("{}: {} of {} images unmatched (no image of every other camera within {:.3f} ms, "
                    "or a repeated stamp)",
                    info_.camera_names[cam], unmatched_[cam], cameras_[cam].images.size(),
                    static_cast<double>(options_.pair_tolerance_ns) * 1e-6));
    warn(info_.notes.back());
  }
  if (frame_t_ns_.empty()) {
    throw make_error("{}: no frame set with an image of every camera ({}) within {:.3f} ms of each other", bag,
                     fmt::join(info_.camera_names, ", "), static_cast<double>(options_.pair_tolerance_ns) * 1e-6);
  }
  info_.num_frames = frame_t_ns_.size();
}

Image16 BagDatasetReader::decode(std::size_t cam, const ImageEntry& entry) const {
  const std::string where = fmt::format("{}: {} image at {} ns", source_->name(), info_.camera_names[cam], entry.t_ns);
  const std::vector<uint8_t> bytes = source_->read(entry.ref);
  if (cameras_[cam].kind == RosMessageKind::CompressedImage) {
    return decode_compressed_image(decode_ros_compressed_image(bytes, source_->wire_format(), where), where);
  }
  return decode_raw_image(decode_ros_image(bytes, source_->wire_format(), where), where);
}

FrameSet BagDatasetReader::load_frame(std::size_t index) const {
  VKVIO_ENSURE(index < frame_t_ns_.size(), "frame {} of {}", index, frame_t_ns_.size());
  FrameSet frame;
  frame.t_ns = frame_t_ns_[index];
  frame.frame_index = index;
  frame.images.resize(info_.num_cameras);
  const auto decode_camera = [&](std::size_t cam) {
    const ImageEntry& entry = frame_images_[index][cam];
    frame.images[cam] = decode(cam, entry);
    check_frame_image_size({frame.images[cam].width(), frame.images[cam].height()},
                           fmt::format("{}: {} image at {} ns", source_->name(), info_.camera_names[cam], entry.t_ns),
                           info_.resolution[cam], info_.camera_names[cam]);
  };
  if (info_.num_cameras == 1) {
    decode_camera(0);
  } else {
    tbb::parallel_for(std::size_t{0}, info_.num_cameras, decode_camera);
  }
  return frame;
}

std::unique_ptr<DatasetReader> open_bag(const fs::path& path, const BagOptions& options) {
  const std::string ext = path.extension().string();
  if (!fs::exists(path)) throw make_error("{}: bag not found", path.string());
  if (ext == ".bag") {
    return std::make_unique<BagDatasetReader>(std::make_unique<Ros1BagFile>(path), DatasetFormat::Ros1Bag, options);
  }
  const fs::path folder = ext == ".db3" ? path.parent_path() : path;
  // A lone .mcap file (ros2 bag record's output holds one too, beside a metadata.yaml that adds nothing we read).
  if (ext == ".mcap" && !is_file_noexcept(folder.parent_path() / "metadata.yaml")) {
    return std::make_unique<BagDatasetReader>(std::make_unique<McapFile>(path), DatasetFormat::Ros2Bag, options);
  }
  const fs::path bag_folder = ext == ".mcap" ? path.parent_path() : folder;
  const Ros2BagMetadata metadata = read_ros2_bag_metadata(bag_folder);
  if (metadata.storage == "mcap") {
    return std::make_unique<BagDatasetReader>(std::make_unique<McapFile>(metadata.files, bag_folder.string()),
                                              DatasetFormat::Ros2Bag, options);
  }
  return std::make_unique<BagDatasetReader>(std::make_unique<Ros2BagDb>(bag_folder, metadata), DatasetFormat::Ros2Bag,
                                            options);
}

}  // namespace vkvio::io
