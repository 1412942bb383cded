// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/input_recording.hpp"

#include <array>
#include <cstring>
#include <fstream>
#include <string>
#include <type_traits>

#include "vkvio/core/error.hpp"

namespace vkvio::backend {
namespace {

// Layout (little-endian, as written by the host; the file is a benchmark input, not an archive):
// magic, u32 version, u32 cameras, u64 ground-truth poses × (i64 t_ns, 7 f64 p xyz q xyzw),
// then events: u8 kind; Imu: i64 t_ns, 6 f64 (gyro, accel); Frame: i64 t_ns, u64 frame index,
// per camera u32 count × (u64 id, 2 f32 px); Reset: nothing. A u8 0 ends the file.
constexpr std::array<char, 8> kMagic{'V', 'K', 'V', 'I', 'O', 'B', 'E', 'R'};
constexpr uint32_t kVersion = 1;
constexpr uint8_t kEnd = 0;
/// Far above any real rig or frame; a larger count means a corrupt file, not a huge allocation.
constexpr uint32_t kMaxCameras = 64;
constexpr uint32_t kMaxKeypoints = 1u << 20;

class Writer {
 public:
  explicit Writer(const std::filesystem::path& path) : path_(path), out_(path, std::ios::binary | std::ios::trunc) {
    if (!out_) throw make_error("{}: cannot open for writing", path.string());
  }
  template <typename T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    out_.write(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  void finish() {
    out_.flush();
    if (!out_) throw make_error("{}: write failed", path_.string());
  }

 private:
  std::filesystem::path path_;
  std::ofstream out_;
};

class Reader {
 public:
  explicit Reader(const std::filesystem::path& path) : path_(path), in_(path, std::ios::binary) {
    if (!in_) throw make_error("{}: cannot open", path.string());
  }
  template <typename T>
  T get(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    T v{};
    in_.read(reinterpret_cast<char*>(&v), sizeof(T));
    if (!in_) throw make_error("{}: truncated backend recording (reading {})", path_.string(), what);
    return v;
  }
  [[nodiscard]] std::string path() const { return path_.string(); }

 private:
  std::filesystem::path path_;
  std::ifstream in_;
};

void put_vec3(Writer& w, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) w.put(v(i));
}
Eigen::Vector3d get_vec3(Reader& r, const char* what) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v(i) = r.get<double>(what);
  return v;
}

}  // namespace

std::size_t BackendRecording::num_frames() const {
  std::size_t n = 0;
  for (const RecordedEvent& e : events) n += e.kind == RecordedEvent::Kind::Frame ? 1 : 0;
  return n;
}

void write_recording(const std::filesystem::path& path, const BackendRecording& recording) {
  Writer w(path);
  for (const char c : kMagic) w.put(c);
  w.put(kVersion);
  w.put(static_cast<uint32_t>(recording.num_cameras));
  w.put(static_cast<uint64_t>(recording.ground_truth.size()));
  for (const StampedGroundTruth& g : recording.ground_truth) {
    w.put(g.t_ns);
    put_vec3(w, g.T_world_imu.translation());
    const Eigen::Quaterniond q = g.T_world_imu.unit_quaternion();
    for (const double c : {q.x(), q.y(), q.z(), q.w()}) w.put(c);
  }
  for (const RecordedEvent& e : recording.events) {
    w.put(static_cast<uint8_t>(e.kind));
    switch (e.kind) {
      case RecordedEvent::Kind::Imu:
        w.put(e.imu.t_ns);
        put_vec3(w, e.imu.gyro_rad_s);
        put_vec3(w, e.imu.accel_m_s2);
        break;
      case RecordedEvent::Kind::Frame:
        if (static_cast<int>(e.frame.cams.size()) != recording.num_cameras) {
          throw make_error("{}: frame t_ns {} has {} cameras, the recording {}", path.string(), e.frame.t_ns,
                           e.frame.cams.size(), recording.num_cameras);
        }
        w.put(e.frame.t_ns);
        w.put(static_cast<uint64_t>(e.frame.frame_index));
        for (const auto& kps : e.frame.cams) {
          w.put(static_cast<uint32_t>(kps.size()));
          for (const Keypoint& kp : kps) {
            w.put(static_cast<uint64_t>(kp.id));
            w.put(kp.px.x());
            w.put(kp.px.y());
          }
        }
        break;
      case RecordedEvent::Kind::Reset: break;
    }
  }
  w.put(kEnd);
  w.finish();
}

BackendRecording read_recording(const std::filesystem::path& path) {
  Reader r(path);
  for (const char c : kMagic) {
    if (r.get<char>("the header") != c) throw make_error("{}: not a VkVIO backend recording (bad magic)", r.path());
  }
  const auto version = r.get<uint32_t>("the version");
  if (version != kVersion)
    throw make_error("{}: recording version {}, this build reads {}", r.path(), version, kVersion);
  BackendRecording rec;
  const auto cams = r.get<uint32_t>("the camera count");
  if (cams == 0 || cams > kMaxCameras) throw make_error("{}: camera count {} is out of range", r.path(), cams);
  rec.num_cameras = static_cast<int>(cams);
  const auto num_gt = r.get<uint64_t>("the ground-truth count");
  for (uint64_t i = 0; i < num_gt; ++i) {
    StampedGroundTruth g;
    g.t_ns = r.get<int64_t>("a ground-truth pose");
    const Eigen::Vector3d p = get_vec3(r, "a ground-truth pose");
    Eigen::Quaterniond q;
    q.x() = r.get<double>("a ground-truth pose");
    q.y() = r.get<double>("a ground-truth pose");
    q.z() = r.get<double>("a ground-truth pose");
    q.w() = r.get<double>("a ground-truth pose");
    g.T_world_imu = SE3d(q.normalized(), p);
    rec.ground_truth.push_back(g);
  }
  for (;;) {
    const auto kind = r.get<uint8_t>("an event");
    if (kind == kEnd) break;
    RecordedEvent e;
    switch (kind) {
      case static_cast<uint8_t>(RecordedEvent::Kind::Imu):
        e.kind = RecordedEvent::Kind::Imu;
        e.imu.t_ns = r.get<int64_t>("an IMU sample");
        e.imu.gyro_rad_s = get_vec3(r, "an IMU sample");
        e.imu.accel_m_s2 = get_vec3(r, "an IMU sample");
        break;
      case static_cast<uint8_t>(RecordedEvent::Kind::Frame): {
        e.kind = RecordedEvent::Kind::Frame;
        e.frame.t_ns = r.get<int64_t>("a frame");
        e.frame.frame_index = static_cast<std::size_t>(r.get<uint64_t>("a frame"));
        e.frame.cams.resize(cams);
        for (auto& kps : e.frame.cams) {
          const auto n = r.get<uint32_t>("a keypoint count");
          if (n > kMaxKeypoints) {
            throw make_error("{}: frame t_ns {} has {} keypoints in a camera (corrupt?)", r.path(), e.frame.t_ns, n);
          }
          kps.resize(n);
          for (Keypoint& kp : kps) {
            kp.id = r.get<uint64_t>("a keypoint");
            kp.px.x() = r.get<float>("a keypoint");
            kp.px.y() = r.get<float>("a keypoint");
          }
        }
        break;
      }
      case static_cast<uint8_t>(RecordedEvent::Kind::Reset): e.kind = RecordedEvent::Kind::Reset; break;
      default: throw make_error("{}: unknown event kind {} (corrupt recording)", r.path(), kind);
    }
    rec.events.push_back(std::move(e));
  }
  return rec;
}

RecordingEstimator::RecordingEstimator(std::unique_ptr<VioEstimator> inner, BackendRecording& out)
    : inner_(std::move(inner)), out_(out) {
  VKVIO_ENSURE(inner_ != nullptr, "RecordingEstimator needs an estimator");
  if (!out_.events.empty()) out_.events.push_back(RecordedEvent{RecordedEvent::Kind::Reset, {}, {}});
}

void RecordingEstimator::add_imu(const ImuSample& raw) {
  out_.events.push_back(RecordedEvent{RecordedEvent::Kind::Imu, raw, {}});
  inner_->add_imu(raw);
}

std::optional<PoseEstimate> RecordingEstimator::add_frame(const FrameObservations& observations) {
  RecordedEvent e{RecordedEvent::Kind::Frame, {}, observations};
  for (auto& kps : e.frame.cams) {
    for (Keypoint& kp : kps) kp.score = 0;
  }
  out_.events.push_back(std::move(e));
  return inner_->add_frame(observations);
}

}  // namespace vkvio::backend
