// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/asl_dataset_writer.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "vkvio/core/error.hpp"
#include "vkvio/io/checked_file.hpp"
#include "vkvio/io/frame_stream.hpp"
#include "vkvio/io/png_io.hpp"

namespace vkvio::io {
namespace fs = std::filesystem;

namespace {

class CsvFile {
 public:
  CsvFile(const fs::path& path, const char* header) : out_(path) { out_.write(std::string(header) + '\n'); }
  void line(const std::string& text) { out_.write(text + '\n'); }
  void close() { out_.close(); }  // checked: a full disk is an error naming the file

 private:
  CheckedFile out_;
};

void write_image(const fs::path& path, const Image16& image) {
  const bool eight_bit =
      std::all_of(image.pixels().begin(), image.pixels().end(), [](uint16_t v) { return (v & 0xFF) == 0; });
  if (!eight_bit) {
    write_png_u16(path, image);
    return;
  }
  Image8 narrow(image.width(), image.height());
  std::transform(image.pixels().begin(), image.pixels().end(), narrow.pixels().begin(),
                 [](uint16_t v) { return static_cast<uint8_t>(v >> 8); });
  write_png(path, narrow);
}

}  // namespace

AslWriteStats write_asl_dataset(const DatasetReader& dataset, const fs::path& out,
                                const std::function<void(std::size_t, std::size_t)>& on_frame,
                                const std::atomic<bool>* stop) {
  const fs::path mav0 = out / "mav0";
  std::error_code ec;
  if (fs::exists(mav0, ec)) throw make_error("{}: already exists; give an empty or new output folder", mav0.string());
  const DatasetInfo& info = dataset.info();
  std::vector<CsvFile> frame_lists;
  frame_lists.reserve(info.num_cameras);
  for (std::size_t cam = 0; cam < info.num_cameras; ++cam) {
    const fs::path dir = mav0 / fmt::format("cam{}", cam);
    fs::create_directories(dir / "data", ec);
    if (ec) throw make_error("{}: cannot create folder: {}", (dir / "data").string(), ec.message());
    frame_lists.emplace_back(dir / "data.csv", "#timestamp [ns],filename");
  }
  AslWriteStats stats;
  FrameStream stream(dataset);
  stats.frames_expected = stream.size();
  while (true) {
    if (stop != nullptr && stop->load()) {
      stats.interrupted = true;
      break;
    }
    std::optional<FrameSet> frame = stream.next();
    if (!frame) break;
    const std::string name = fmt::format("{}.png", frame->t_ns);
    for (std::size_t cam = 0; cam < info.num_cameras; ++cam) {
      write_image(mav0 / fmt::format("cam{}", cam) / "data" / name, frame->images[cam]);
      frame_lists[cam].line(fmt::format("{},{}", frame->t_ns, name));
    }
    ++stats.frames;
    if (on_frame) on_frame(stats.frames, stream.size());
  }
  for (CsvFile& list : frame_lists) list.close();

  if (!dataset.imu().empty()) {
    fs::create_directories(mav0 / "imu0", ec);
    CsvFile imu(mav0 / "imu0" / "data.csv",
                "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],a_RS_S_x [m s^-2],"
                "a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]");
    for (const ImuSample& s : dataset.imu()) {
      imu.line(fmt::format("{},{},{},{},{},{},{}", s.t_ns, s.gyro_rad_s.x(), s.gyro_rad_s.y(), s.gyro_rad_s.z(),
                           s.accel_m_s2.x(), s.accel_m_s2.y(), s.accel_m_s2.z()));
    }
    imu.close();
    stats.imu_samples = dataset.imu().size();
  }
  if (!dataset.ground_truth().empty()) {
    fs::create_directories(mav0 / "state_groundtruth_estimate0", ec);
    CsvFile gt(mav0 / "state_groundtruth_estimate0" / "data.csv",
               "#timestamp,p_RS_R_x [m],p_RS_R_y [m],p_RS_R_z [m],q_RS_w [],q_RS_x [],q_RS_y [],q_RS_z []");
    for (const GroundTruthPose& p : dataset.ground_truth()) {
      const Eigen::Vector3d t = p.T_world_imu.translation();
      const Eigen::Quaterniond q = p.T_world_imu.unit_quaternion();
      gt.line(fmt::format("{},{},{},{},{},{},{},{}", p.t_ns, t.x(), t.y(), t.z(), q.w(), q.x(), q.y(), q.z()));
    }
    gt.close();
    stats.ground_truth_poses = dataset.ground_truth().size();
  }
  return stats;
}

}  // namespace vkvio::io
