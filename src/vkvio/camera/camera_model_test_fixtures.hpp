// SPDX-License-Identifier: BSD-3-Clause
// The camera model tests' cases: every model with real intrinsics (values copied from
// ../shared/data/calib/*.json so the tests do not need ../shared), and pixel grids over an image.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "vkvio/camera/camera_model.hpp"
#include "vkvio/core/error.hpp"

namespace vkvio::camera::test_fixtures {

struct ModelCase {
  std::string name;
  CameraType type;
  std::vector<double> params;
  double rpmax;
  int width;
  int height;
  /// Fraction of the image grid that must unproject validly (the rest lies beyond rpmax).
  double min_valid_fraction = 1.0;
};

inline std::ostream& operator<<(std::ostream& os, const ModelCase& c) { return os << c.name; }

inline CameraModel<double> make_model(const ModelCase& c) {
  return CameraModel<double>(
      c.type, Eigen::Map<const Eigen::VectorXd>(c.params.data(), static_cast<Eigen::Index>(c.params.size())), c.rpmax);
}

inline std::vector<ModelCase> model_cases() {
  return {
      // kitti_raw_0001/basalt_calib.json cam0
      {"kitti_pinhole", CameraType::Pinhole, {721.5377, 721.5377, 609.5593, 172.854}, 0, 1242, 375},
      // basalt_euroc_ds_calib.json cam0, cam1
      {"euroc_ds_cam0",
       CameraType::DoubleSphere,
       {349.7560023050409, 348.72454229977035, 365.89440762590147, 249.32995565708703, -0.2409573942178872,
        0.566996899163044},
       0,
       752,
       480},
      {"euroc_ds_cam1",
       CameraType::DoubleSphere,
       {361.6713883800533, 360.5856493689301, 379.40818394080867, 255.9772968522045, -0.21300835384809327,
        0.5767008625037023},
       0,
       752,
       480},
      // basalt_tumvi_512_ds_calib.json cam0
      {"tumvi_ds_cam0",
       CameraType::DoubleSphere,
       {158.28600034966976, 158.2743455478755, 254.96116578191652, 256.8894394501779, -0.17213086034353242,
        0.5931177593944744},
       0,
       512,
       512},
      // basalt_euroc_eucm_calib.json cam0
      {"euroc_eucm_cam0",
       CameraType::Eucm,
       {460.76484651566466, 459.4051018049483, 365.8937161309615, 249.33499869752444, 0.5903365915227143,
        1.127468196965374},
       0,
       752,
       480},
      // basalt_tumvi_512_eucm_calib.json cam0
      {"tumvi_eucm_cam0",
       CameraType::Eucm,
       {191.14799836282188, 191.13150963902817, 254.9585771534443, 256.88154645599445, 0.6291060881178562,
        1.0418067381860867},
       0,
       512,
       512},
      // No UCM calibration ships with Basalt: the EuRoC EUCM cam0 with β = 1 is a UCM.
      {"euroc_ucm_cam0",
       CameraType::Ucm,
       {460.76484651566466, 459.4051018049483, 365.8937161309615, 249.33499869752444, 0.5903365915227143},
       0,
       752,
       480},
      // monadofork_msdmi_calib.json cam0 (Valve Index, 960×960 fisheye)
      {"msdmi_kb4_cam0",
       CameraType::KannalaBrandt4,
       {420.52740656467927, 420.668449021409, 469.48259744072743, 479.1369038467134, 0.19293820423427943,
        0.04211519667505778, -0.2331148927645627, 0.09541027202996667},
       0,
       960,
       960},
      // monadofork_odysseyplus_kb4_calib.json cam0
      {"odyssey_kb4_cam0",
       CameraType::KannalaBrandt4,
       {268.195975920864, 268.0574654154223, 323.31709283956957, 245.75222869648525, 0.0786766526301811,
        -0.030847669265979545, 0.20850845540314142, -0.1196923005962833},
       // Its polynomial folds back at θ ≈ 62° (d'(θ) = 0, r ≈ 330 px): the image corners beyond
       // have no unique ray (measured: 93.3 % of the grid valid).
       0,
       640,
       480,
       0.93},
      // monadofork_euroc_rt8_calib.json cam0 (EuRoC's radtan4; rpmax = −1: estimated)
      {"euroc_rt8_cam0",
       CameraType::PinholeRadtan8,
       {460.76484651566466, 459.4051018049483, 365.8937161309615, 249.33499869752444, -0.28340811, 0.07395907,
        0.00019359, 1.76187114e-05, 0, 0, 0, 0},
       -1,
       752,
       480},
      // monadofork_odysseyplus_rt8_calib.json cam0 (rational, rpmax given)
      {"odyssey_rt8_cam0",
       CameraType::PinholeRadtan8,
       {269.0600776672363, 269.1679859161377, 324.3333053588867, 245.22674560546875, 0.6257319450378418,
        0.4661203622817993, -0.00018502399325370789, -4.288297350285575e-05, 0.004179582931101322, 0.8943193554878235,
        0.5425397753715515, 0.06621214747428894},
       2.794111490249634,
       640,
       480,
       0.985},  // corners beyond rpmax (measured 98.98 % valid)
      // monadofork_reverbg2v2_calib.json cam3 (the strongest distortion of the shipped files)
      {"reverb_rt8_cam3",
       CameraType::PinholeRadtan8,
       {269.9808987218249, 269.82076215245615, 319.68889878682285, 231.3927248623884, 1.2392768215509267,
        1.1654287666581455, -0.00039681538787651125, -0.00010710577898654932, -0.023350686669964853, 1.4963673920946077,
        1.4417339326061702, 0.09151484955579714},
       2.2405230121138824,
       640,
       480,
       0.97},  // measured 97.4 % valid
  };
}

/// Pixels on a grid over the whole image, borders included.
inline std::vector<Eigen::Vector2d> image_grid(int width, int height, double step_px) {
  std::vector<Eigen::Vector2d> out;
  for (double v = 0; v <= height - 1 + 1e-9; v += step_px) {
    for (double u = 0; u <= width - 1 + 1e-9; u += step_px) out.emplace_back(u, v);
  }
  for (double u = 0; u <= width - 1; u += step_px) out.emplace_back(u, height - 1);
  for (double v = 0; v <= height - 1; v += step_px) out.emplace_back(width - 1, v);
  return out;
}

/// The case of that name (a test of one model's domain).
inline ModelCase find_case(const std::string& name) {
  for (const auto& c : model_cases()) {
    if (c.name == name) return c;
  }
  throw Error("no model case " + name);
}

}  // namespace vkvio::camera::test_fixtures
