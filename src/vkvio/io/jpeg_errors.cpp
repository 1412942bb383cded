// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/jpeg_errors.hpp"

namespace vkvio::io {
namespace {

[[noreturn]] void on_jpeg_error(j_common_ptr info) {
  auto* errors = reinterpret_cast<JpegErrors*>(info->err);
  (*info->err->format_message)(info, errors->message);
  std::longjmp(errors->jump, 1);
}

}  // namespace

jpeg_error_mgr* JpegErrors::error_manager() {
  jpeg_std_error(&manager);
  manager.error_exit = on_jpeg_error;
  return &manager;
}

}  // namespace vkvio::io
