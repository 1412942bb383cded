// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/backend/sqrt_vio_estimator.hpp"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "vkvio/backend/average_depth.hpp"
#include "vkvio/backend/keyframe_policy.hpp"
#include "vkvio/backend/reprojection.hpp"
#include "vkvio/backend/state_covariance.hpp"
#include "vkvio/backend/static_init.hpp"
#include "vkvio/backend/window_marginalizer.hpp"
#include "vkvio/core/error.hpp"
#include "vkvio/core/time.hpp"

namespace vkvio::backend {
namespace {

/// Optimisation starts once the window holds more than this many states.
constexpr std::size_t kMinStatesToOptimize = 4;

}  // namespace

template <typename Scalar>
SqrtVioEstimator<Scalar>::SqrtVioEstimator(const BackendConfig& config, const camera::Calibration& calib)
    : config_(config), calib_(calib), average_depth_m_(config.default_depth_m) {
  config_.validate();
  if (calib.cameras.empty()) throw Error("backend: the calibration has no cameras");
  if (calib.T_imu_cam.size() != calib.cameras.size()) {
    throw make_error("backend: the calibration has {} cameras but {} T_imu_cam entries", calib.cameras.size(),
                     calib.T_imu_cam.size());
  }
  for (std::size_t i = 0; i < calib.cameras.size(); ++i) {
    window_.cameras.push_back(calib.cameras[i].template cast<Scalar>());
    window_.T_i_c.push_back(calib.T_imu_cam[i].template cast<Scalar>());
  }
  window_.gravity_world = Eigen::Vector3d(0, 0, -config.gravity_m_s2);
  window_.bias_walk.gyro_bias_std = calib.imu.gyro_bias_std;
  window_.bias_walk.accel_bias_std = calib.imu.accel_bias_std;
  window_.obs_std_dev_px = static_cast<Scalar>(config.obs_std_dev_px);
  window_.obs_huber_thresh_px = static_cast<Scalar>(config.obs_huber_thresh_px);
  const ImuNoise noise = ImuNoise::from_calibration(calib.imu);
  accel_var_d_ = noise.accel_var_d;
  gyro_var_d_ = noise.gyro_var_d;
}

template <typename Scalar>
void SqrtVioEstimator<Scalar>::add_imu(const ImuSample& raw) {
  if (!raw.gyro_rad_s.allFinite() || !raw.accel_m_s2.allFinite()) {
    throw make_error("backend: IMU sample at t_ns {} is not finite", raw.t_ns);
  }
  if (raw.t_ns <= last_imu_t_ns_) {
    throw make_error("backend: IMU sample t_ns {} is not after the previous one ({})", raw.t_ns, last_imu_t_ns_);
  }
  last_imu_t_ns_ = raw.t_ns;
  imu_.push_back(calibrate_sample(calib_.imu, raw));
}

template <typename Scalar>
std::optional<ImuPreintegration> SqrtVioEstimator<Scalar>::integrate_imu(int64_t t0_ns, int64_t t1_ns,
                                                                         const Eigen::Vector3d& bias_gyro,
                                                                         const Eigen::Vector3d& bias_accel) const {
  ImuPreintegration preint(t0_ns, bias_gyro, bias_accel);
  // A step ending on sample s uses s and the sample before it (BackendConfig::imu_midpoint): measured
  // only if the two real samples are close; inside a gap s is held and the variance is the
  // unmeasured motion's (BackendConfig::imu_gap_ns).
  const Eigen::Vector3d gap_accel_var =
      Eigen::Vector3d::Constant(config_.imu_gap_accel_std_m_s2 * config_.imu_gap_accel_std_m_s2);
  const Eigen::Vector3d gap_gyro_var =
      Eigen::Vector3d::Constant(config_.imu_gap_gyro_std_rad_s * config_.imu_gap_gyro_std_rad_s);
  const ImuSample* previous = consumed_imu_.t_ns != INT64_MIN ? &consumed_imu_ : nullptr;
  // One step over (start, end_t_ns]; `s` is the first sample at or after end_t_ns.
  const auto step = [&](int64_t end_t_ns, const ImuSample& s) {
    const bool gap = previous != nullptr && s.t_ns - previous->t_ns > config_.imu_gap_ns;
    Eigen::Vector3d gyro = s.gyro_rad_s;
    Eigen::Vector3d accel = s.accel_m_s2;
    if (config_.imu_midpoint && previous != nullptr && !gap) {
      const int64_t start_t_ns = t0_ns + preint.delta_t_ns();
      const double mid_t_ns = 0.5 * (static_cast<double>(start_t_ns) + static_cast<double>(end_t_ns));
      const double w = (mid_t_ns - static_cast<double>(previous->t_ns)) / static_cast<double>(s.t_ns - previous->t_ns);
      gyro = previous->gyro_rad_s + w * (s.gyro_rad_s - previous->gyro_rad_s);
      accel = previous->accel_m_s2 + w * (s.accel_m_s2 - previous->accel_m_s2);
    }
    preint.integrate(end_t_ns, gyro, accel, gap ? gap_accel_var.cwiseMax(accel_var_d_) : accel_var_d_,
                     gap ? gap_gyro_var.cwiseMax(gyro_var_d_) : gyro_var_d_);
  };
  const ImuSample* next = nullptr;
  for (const ImuSample& s : imu_) {
    if (s.t_ns <= t0_ns) {
      previous = &s;
      continue;
    }
    if (s.t_ns > t1_ns) {
      next = &s;
      break;
    }
    step(s.t_ns, s);
    previous = &s;
  }
  if (t0_ns + preint.delta_t_ns() < t1_ns) {
    // Basalt closes the interval with the next sample's values; without one, the newest holds.
    if (next == nullptr && !imu_.empty()) next = &imu_.back();
    if (next == nullptr) return std::nullopt;
    if (next == previous) previous = nullptr;  // no later sample to interpolate towards: hold it
    step(t1_ns, *next);
  }
  return preint;
}

template <typename Scalar>
void SqrtVioEstimator<Scalar>::drop_imu_up_to(int64_t t_ns) {
  while (!imu_.empty() && imu_.front().t_ns <= t_ns) {
    consumed_imu_ = imu_.front();
    imu_.pop_front();
  }
}

template <typename Scalar>
bool SqrtVioEstimator<Scalar>::initialize(int64_t t_ns) {
  const auto it = std::find_if(imu_.begin(), imu_.end(), [&](const ImuSample& s) { return s.t_ns >= t_ns; });
  if (it == imu_.end()) return false;
  // Gravity-aligned start at rest at the origin, yaw whatever the minimal rotation gives.
  // Basalt takes roll and pitch from the one sample at the frame; we average the samples of the
  // last kInitAccelWindowNs up to it (21 at 200 Hz), which cuts the accelerometer noise's tilt
  // error by √21 (ADIS16448: 2.9 → 0.6 mrad). Vision corrects that tilt only once landmarks exist;
  // a rig without overlapping cameras standing still has none (no baseline), and the single-sample
  // tilt made the Hilti opposite pair drift 0.11 m in 2 s and then triangulate on that false
  // baseline (ATE 0.084 m on its short window; 0.007 m with the average).
  constexpr int64_t kInitAccelWindowNs = 100'000'000;
  Eigen::Vector3d accel_sum = Eigen::Vector3d::Zero();
  int accel_count = 0;
  for (auto s = imu_.begin(); s != std::next(it); ++s) {
    if (s->t_ns + kInitAccelWindowNs < it->t_ns) continue;
    accel_sum += s->accel_m_s2;
    ++accel_count;
  }
  ImuState<double> s0;
  s0.t_ns = t_ns;
  s0.T_world_imu = SE3d(gravity_aligned_orientation(accel_sum / accel_count), Eigen::Vector3d::Zero());
  StateVar<Scalar> state;
  state.lin = from_double<Scalar>(s0);
  state.linearized = true;
  window_.frame_states[t_ns] = state;
  drop_imu_up_to(t_ns);

  // Initial square-root prior; the bias weights sit on the indices Basalt writes them to
  // ("ba" on 9-11 = gyro bias, "bg" on 12-14 = accel bias; a quirk of Basalt's).
  using MatX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  window_.prior.J = MatX::Zero(15, 15);
  window_.prior.r = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>::Zero(15);
  const auto pose_w = static_cast<Scalar>(std::sqrt(config_.init_pose_weight));
  for (int i : {0, 1, 2, 5}) window_.prior.J(i, i) = pose_w;
  for (int i = 9; i < 12; ++i) window_.prior.J(i, i) = static_cast<Scalar>(std::sqrt(config_.init_ba_weight));
  for (int i = 12; i < 15; ++i) window_.prior.J(i, i) = static_cast<Scalar>(std::sqrt(config_.init_bg_weight));
  initialized_ = true;
  return true;
}

template <typename Scalar>
std::optional<PoseEstimate> SqrtVioEstimator<Scalar>::add_frame(const FrameObservations& observations) {
  const int num_cams = static_cast<int>(window_.cameras.size());
  const int64_t t_ns = observations.t_ns;
  last_times_ = FramePhaseTimes{};
  Stopwatch phase;
  if (static_cast<int>(observations.cams.size()) != num_cams) {
    throw make_error("backend: frame t_ns {} has {} cameras, the calibration has {}", t_ns, observations.cams.size(),
                     num_cams);
  }
  // The new state's IMU prediction runs as a task beside connecting the observations to the
  // landmarks: the two touch disjoint members.
  tbb::task_group prepare_tasks;
  std::optional<ImuPreintegration> preint;
  ImuState<double> predicted;
  int64_t last_t_ns = INT64_MIN;
  if (!initialized_) {
    if (!initialize(t_ns)) return std::nullopt;
  } else {
    last_t_ns = window_.frame_states.rbegin()->first;
    if (t_ns <= last_t_ns) {
      throw make_error("backend: frame t_ns {} is not after the previous frame ({})", t_ns, last_t_ns);
    }
    // integrate_imu() finds nothing only in an empty buffer: refused here, before anything changes.
    if (imu_.empty()) throw make_error("backend: no IMU samples after t_ns {} for frame t_ns {}", last_t_ns, t_ns);
    prepare_tasks.run([&] {
      const ImuState<double> last = to_double(window_.frame_states.rbegin()->second.current());
      preint = integrate_imu(last_t_ns, t_ns, last.bias_gyro, last.bias_accel);
      if (preint) predicted = preint->predict(last, window_.gravity_world);
    });
  }

  // Keep the frontend result with ids sorted, for the triangulation look-ups and the walk below.
  FrameObservations& frame = frames_[t_ns];
  frame = observations;
  tbb::parallel_for(std::size_t{0}, frame.cams.size(), [&](std::size_t cam) {
    std::sort(frame.cams[cam].begin(), frame.cams[cam].end(),
              [](const Keypoint& a, const Keypoint& b) { return a.id < b.id; });
  });

  // Connect observations of known landmarks: the sorted ids against the landmark map's (ascending
  // too), one walk per camera instead of a tree look-up per keypoint. This frame's observation is
  // the newest of every landmark: inserted at the end of its map.
  num_points_connected_.clear();
  int connected0 = 0, unconnected0 = 0;
  int connected_all = 0, unconnected_all = 0;
  auto& landmarks = window_.landmarks.landmarks();
  for (int cam = 0; cam < num_cams; ++cam) {
    auto lm = landmarks.begin();
    for (const Keypoint& kp : frame.cams[cam]) {
      while (lm != landmarks.end() && lm->first < kp.id) ++lm;
      if (lm != landmarks.end() && lm->first == kp.id) {
        lm->second.obs.insert_or_assign(lm->second.obs.end(), FrameCamId{t_ns, cam}, kp.px.template cast<Scalar>());
        ++num_points_connected_[lm->second.host.t_ns];
        ++connected_all;
        if (cam == 0) ++connected0;
      } else {
        ++unconnected_all;
        if (cam == 0) ++unconnected0;
      }
    }
  }
  prepare_tasks.wait();
  if (last_t_ns != INT64_MIN) {
    if (!preint) throw make_error("backend: no IMU samples after t_ns {} for frame t_ns {}", last_t_ns, t_ns);
    StateVar<Scalar> state;
    state.lin = from_double<Scalar>(predicted);
    state.lin.t_ns = t_ns;
    window_.imu_factors.emplace(last_t_ns, ImuFactor{*preint, preint->sqrt_information()});
    window_.frame_states[t_ns] = state;
    drop_imu_up_to(t_ns);
  }
  // Basalt decides on camera 0 alone. When camera 0 sees nothing (covered,
  // blinded, black frames) that rule takes no keyframe at all, so the other cameras' new points
  // never become landmarks and the window starves; then the same ratio over all cameras decides.
  // With camera 0 seeing anything the decision is Basalt's.
  const bool cam0_blind = connected0 + unconnected0 == 0;
  const bool is_keyframe =
      window_.kf_ids.empty() ||
      should_take_keyframe(cam0_blind ? connected_all : connected0, cam0_blind ? unconnected_all : unconnected0,
                           frames_after_kf_, config_.new_kf_keypoints_thresh, config_.min_frames_after_kf);
  last_times_.prepare_ms = phase.elapsed_ms();
  phase.reset();
  if (is_keyframe) {
    window_.kf_ids.insert(t_ns);
    frames_after_kf_ = 0;
    int created = 0;
    const int host_cams = config_.triangulate_with_all_cams ? num_cams : 1;
    for (int cam = 0; cam < host_cams; ++cam) triangulate_new_landmarks(frame, cam, &created);
    num_points_kf_[t_ns] = created;
  } else {
    ++frames_after_kf_;
  }
  last_times_.triangulate_ms = phase.elapsed_ms();
  phase.reset();

  // Landmarks this frame does not see: a walk over every landmark's observations, which the
  // optimisation does not change (it moves only the landmarks' u and ρ), so it runs beside it.
  MarginalizationInput marg_input;
  tbb::task_group lost_task;
  lost_task.run([&] {
    for (const auto& [id, lm] : window_.landmarks.landmarks()) {
      const auto it = lm.obs.lower_bound(FrameCamId{t_ns, 0});
      if (it == lm.obs.end() || it->first.t_ns != t_ns) marg_input.lost_landmarks.insert(id);
    }
  });

  if (window_.frame_states.size() > kMinStatesToOptimize) opt_started_ = true;
  last_stats_ = OptimizeStats{};
  if (!opt_started_) lost_task.wait();
  // The previous frame's marginalisation QR ran on past that frame's end (beside the caller's
  // work between frames and this frame's preparation, none of which reads the prior): its prior
  // is installed here, before anything reads it, re-expressed with the same deltas as at that
  // frame's end (the preparation adds a state and landmarks, and changes no delta).
  double prior_wait_ms = 0;
  double prior_update_ms = 0;
  install_pending_prior(&prior_wait_ms, &prior_update_ms);
  if (opt_started_) {
    last_stats_ = optimize_window(window_, config_, optimizer_workspace_);
    lost_task.wait();
    marg_input.num_points_connected = num_points_connected_;
    marg_input.num_points_kf = num_points_kf_;
    const MarginalizationResult marg = marginalize_window(window_, config_, marg_input, &pending_prior_);
    for (const int64_t t : marg.frames_removed) frames_.erase(t);
    if (marg.marginalized) {
      prior_observations_.record(marg.landmarks_removed, t_ns);
      prior_observations_.forget_before(frames_.begin()->first);
    }
    for (const int64_t t : marg.keyframes_removed) num_points_kf_.erase(t);
    last_times_.marginalize_linearize_ms = marg.linearize_ms;
    last_times_.marginalize_stack_ms = marg.stack_ms;
    last_times_.marginalize_qr_ms = marg.qr_ms;
    last_times_.marginalize_update_ms = marg.update_ms;
    last_times_.marginalized_landmarks = marg.num_landmarks;
    last_times_.marginalized_keyframe = !marg.keyframes_removed.empty();
  }
  last_times_.optimize = last_stats_;
  phase.reset();
  // The average depth (for the frontend's next frame) and the estimate only read the window: they
  // run beside each other, and beside the marginalisation's QR, which the next frame waits for
  // (its prior's JᵀJ is then formed beside that frame's first landmark pass). The covariance
  // reads the prior: with it, the prior is installed here.
  double qr_wait_ms = 0;
  if (config_.compute_covariance) install_pending_prior(&qr_wait_ms, &prior_update_ms);
  // Isolated: waiting here, this thread would otherwise take the QR's task from its own queue and
  // run it before returning, and the QR would no longer overlap what follows the frame.
  PoseEstimate estimate;
  tbb::this_task_arena::isolate([&] {
    tbb::task_group side_tasks;
    side_tasks.run(
        [&] { average_depth_m_ = harmonic_average_depth_m(window_, frames_.at(t_ns), config_.default_depth_m); });
    estimate = make_estimate(is_keyframe);
    side_tasks.wait();
  });
  // Waits for a QR, this frame's or the previous one's, and the prior's re-expression.
  last_times_.marginalize_qr_ms = prior_wait_ms + qr_wait_ms;
  last_times_.marginalize_update_ms += prior_update_ms;
  last_times_.finish_ms = std::max(0.0, phase.elapsed_ms() - qr_wait_ms);
  return estimate;
}

template <typename Scalar>
void SqrtVioEstimator<Scalar>::install_pending_prior(double* wait_ms, double* update_ms) {
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> hessian;
  if (pending_prior_.install(window_, wait_ms, update_ms, &hessian)) {
    adopt_prior_hessian(window_, optimizer_workspace_, std::move(hessian));
  }
}

template <typename Scalar>
KeypointsPerCamera SqrtVioEstimator<Scalar>::predict_keypoints(const FrameObservations& last, int64_t t_next_ns) const {
  KeypointsPerCamera out(window_.cameras.size());
  if (!initialized_) return out;
  const ImuState<double> newest = to_double(window_.frame_states.rbegin()->second.current());
  ImuState<double> predicted = newest;
  if (t_next_ns > newest.t_ns) {
    const std::optional<ImuPreintegration> preint =
        integrate_imu(newest.t_ns, t_next_ns, newest.bias_gyro, newest.bias_accel);
    if (!preint) return out;
    predicted = preint->predict(newest, window_.gravity_world);
  }
  // Each landmark's own distance is used, not Basalt's single global depth guess.
  ObservationGeometry<Scalar> g;
  g.T_w_i_target = predicted.T_world_imu.template cast<Scalar>();
  for (std::size_t cam = 0; cam < last.cams.size() && cam < out.size(); ++cam) {
    g.T_i_c_target = window_.T_i_c[cam];
    for (const Keypoint& kp : last.cams[cam]) {
      const Landmark<Scalar>* lm = window_.landmarks.find(kp.id);
      if (lm == nullptr || !window_.pose_of(lm->host.t_ns, nullptr, &g.T_w_i_host)) continue;
      g.T_i_c_host = window_.T_i_c[lm->host.cam];
      Eigen::Matrix<Scalar, 2, 1> px;
      if (!window_.cameras[cam].project(landmark_in_target(g, lm->u, lm->inverse_distance), px) || !px.allFinite()) {
        continue;
      }
      out[cam].push_back(Keypoint{kp.id, px.template cast<float>(), kp.score});
    }
  }
  return out;
}

template <typename Scalar>
PoseEstimate SqrtVioEstimator<Scalar>::make_estimate(bool is_keyframe) const {
  const ImuState<double> s = to_double(window_.frame_states.rbegin()->second.current());
  PoseEstimate e;
  e.t_ns = s.t_ns;
  e.T_world_imu = s.T_world_imu;
  e.v_world_imu = s.v_world_imu;
  e.bias_gyro = s.bias_gyro;
  e.bias_accel = s.bias_accel;
  e.is_keyframe = is_keyframe;
  e.num_landmarks = static_cast<int>(window_.landmarks.size());
  e.num_observations = static_cast<int>(window_.landmarks.num_observations());
  e.observations_per_camera.assign(window_.cameras.size(), 0);
  e.landmarks_hosted_per_camera.assign(window_.cameras.size(), 0);
  for (const auto& [id, lm] : window_.landmarks.landmarks()) {
    ++e.landmarks_hosted_per_camera[static_cast<std::size_t>(lm.host.cam)];
    for (const auto& [where, px] : lm.obs) ++e.observations_per_camera[static_cast<std::size_t>(where.cam)];
  }
  e.num_iterations = last_stats_.iterations;
  if (config_.compute_covariance) e.covariance = newest_state_covariance(window_);
  if (config_.report_landmarks) e.landmarks_world = landmarks_in_world(window_);
  return e;
}

template class SqrtVioEstimator<float>;
template class SqrtVioEstimator<double>;

}  // namespace vkvio::backend
