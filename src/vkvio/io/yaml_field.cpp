// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/yaml_field.hpp"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <cmath>
#include <fstream>
#include <sstream>

#include "vkvio/core/error.hpp"

namespace vkvio::io::detail {

namespace {
/// yaml-cpp's messages quote the offending character as is ("unknown escape character: " and a
/// newline, say): control characters become \xNN so that the error stays one line (found by
/// fuzz_euroc_sensor_yaml and fuzz_kalibr_yaml).
std::string one_line(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f) {
      out += fmt::format("\\x{:02x}", byte);
    } else {
      out += c;
    }
  }
  return out;
}
}  // namespace

YamlField YamlField::load(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::error_code ec;
    throw make_error("{}: cannot open ({})", file, std::filesystem::exists(path, ec) ? "not readable" : "no such file");
  }
  std::stringstream buffer;
  buffer << in.rdbuf();
  std::string text = buffer.str();
  // OpenCV writes "%YAML:1.0", which is not a YAML 1.x directive; yaml-cpp rejects it.
  if (text.rfind("%YAML:", 0) == 0) text[0] = '#';  // the line becomes a comment
  try {
    return YamlField(YAML::Load(text), "", file);
  } catch (const YAML::Exception& e) {
    throw make_error("{}:{}: not valid YAML: {}", file, e.mark.line + 1, one_line(e.msg));
  }
}

bool YamlField::has(const std::string& key) const { return node_.IsMap() && node_[key]; }

YamlField YamlField::operator[](const std::string& key) const {
  const std::string child = where_.empty() ? key : where_ + "." + key;
  if (!node_.IsMap()) {
    if (where_.empty()) throw make_error("{}: expected a YAML mapping with field {}", file_, key);
    fail(fmt::format("is not a mapping (expected one with field {})", key));
  }
  const YAML::Node value = node_[key];
  if (!value) throw make_error("{}: missing field {}", file_, child);
  return YamlField(value, child, file_);
}

YamlField YamlField::operator[](std::size_t index) const {
  return YamlField(node_[index], fmt::format("{}[{}]", where_, index), file_);
}

std::size_t YamlField::sequence_size(std::size_t expected) const {
  if (!node_.IsSequence()) fail("is not a sequence");
  if (expected != 0 && node_.size() != expected)
    fail(fmt::format("has {} entries (expected {})", node_.size(), expected));
  return node_.size();
}

double YamlField::number() const {
  double v = 0;
  if (!node_.IsScalar() || !YAML::convert<double>::decode(node_, v)) {
    fail(node_.IsScalar() ? fmt::format("= \"{}\" is not a number", node_.Scalar()) : "is not a number");
  }
  if (!std::isfinite(v)) fail("is not finite");
  return v;
}

std::string YamlField::string() const {
  if (!node_.IsScalar()) fail("is not a string");
  return node_.Scalar();
}

std::vector<double> YamlField::numbers(std::size_t expected) const {
  const std::size_t n = sequence_size(expected);
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back((*this)[i].number());
  return out;
}

SE3d YamlField::transform() const {
  std::vector<double> v;
  if (node_.IsMap()) {
    // OpenCV matrix: {rows: 4, cols: 4, data: [...]}
    if (static_cast<int>((*this)["rows"].number()) != 4 || static_cast<int>((*this)["cols"].number()) != 4) {
      fail("is not a 4×4 matrix (rows and cols must be 4)");
    }
    v = (*this)["data"].numbers(16);
  } else {
    const std::size_t n = sequence_size();
    if (n == 4 && node_[0].IsSequence()) {
      for (std::size_t r = 0; r < 4; ++r) {
        const auto row = (*this)[r].numbers(4);
        v.insert(v.end(), row.begin(), row.end());
      }
    } else {
      v = numbers(16);
    }
  }
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = v[static_cast<std::size_t>(r * 4 + c)];
  if (T.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) fail("has a last row other than 0 0 0 1");
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const double orth_err = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(orth_err < 1e-4) || !(R.determinant() > 0)) {
    fail(fmt::format("is not a rigid transform (rotation off orthonormal by {:.2g}, det {:.6g})", orth_err,
                     R.determinant()));
  }
  // The nearest rotation (SVD), so printed matrices with ~9 digits give an exact rotation.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d R_exact = svd.matrixU() * svd.matrixV().transpose();
  return SE3d(SO3d(R_exact), T.topRightCorner<3, 1>());
}

void YamlField::fail(const std::string& what) const {
  // `what` may quote the file's own text (a value that is not a number): kept on one line.
  throw make_error("{}: {} {}", file_, where_.empty() ? std::string("document") : where_, one_line(what));
}

}  // namespace vkvio::io::detail
