// SPDX-License-Identifier: BSD-3-Clause
// libjpeg's errors for the JPEG encoder (jpeg_encode) and decoder (bag_images): an error jumps back
// to the caller's setjmp with libjpeg's message, instead of libjpeg's default, which exits the
// program.
#pragma once

#include <csetjmp>
#include <cstdio>  // before jpeglib.h, which uses FILE

#include <jpeglib.h>

namespace vkvio::io {

struct JpegErrors {
  jpeg_error_mgr manager;  ///< first: libjpeg hands its address back, as the JpegErrors
  std::jmp_buf jump;       ///< set by the caller with setjmp before any libjpeg call
  char message[JMSG_LENGTH_MAX] = {};

  /// For jpeg.err: libjpeg's standard manager whose error_exit fills `message` and jumps to `jump`.
  jpeg_error_mgr* error_manager();
};

}  // namespace vkvio::io
