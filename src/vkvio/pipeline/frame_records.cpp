// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/pipeline/frame_records.hpp"

#include <limits>

namespace vkvio::pipeline {

bool backend_ran(const odometry::FrameResult& r) {
  return r.status == odometry::FrameStatus::Processed || r.status == odometry::FrameStatus::BackendFailed;
}

bool frontend_ran(const odometry::FrameResult& r) {
  return backend_ran(r) || r.status == odometry::FrameStatus::FrontendOnly;
}

eval::FrameRecord to_frame_record(const odometry::FrameResult& r) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  eval::FrameRecord rec;
  rec.t_ns = r.t_ns;
  rec.pyramid_ms = r.frontend_times.pyramid_ms;
  rec.tracking_ms = r.frontend_times.tracking_ms;
  rec.detection_ms = r.frontend_times.detection_ms;
  rec.matching_ms = r.frontend_times.matching_ms;
  rec.frontend_ms = r.frontend_times.total_ms;
  rec.backend_ms = backend_ran(r) ? r.backend_ms : kNaN;
  rec.e2e_ms = backend_ran(r) ? r.end_to_end_ms : kNaN;
  rec.tracked_points = r.tracked_points.empty() ? 0 : static_cast<int64_t>(r.tracked_points.front());
  rec.landmarks = r.num_landmarks;
  rec.keyframe = r.is_keyframe;
  rec.state = frame_health_name(r.health);
  return rec;
}

std::vector<eval::FrameRecord> timed_records(const std::vector<odometry::FrameResult>& results) {
  std::vector<eval::FrameRecord> records;
  records.reserve(results.size());
  for (const odometry::FrameResult& r : results) {
    if (frontend_ran(r)) records.push_back(to_frame_record(r));
  }
  return records;
}

}  // namespace vkvio::pipeline
