// SPDX-License-Identifier: BSD-3-Clause
// Decodes a dataset's frames ahead of their consumer on a background thread, so PNG decoding
// overlaps with tracking, while holding at most `capacity` decoded frames in memory.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>

#include "vkvio/core/frame_set.hpp"
#include "vkvio/io/dataset_reader.hpp"

namespace vkvio::io {

struct FrameStreamOptions {
  std::size_t capacity = 8;                                          ///< decoded frames waiting in the queue at most
  std::size_t first_frame = 0;                                       ///< index of the first frame to yield
  std::size_t max_frames = std::numeric_limits<std::size_t>::max();  ///< stop after this many
};

/// Yields frames [first_frame, first_frame + max_frames) of `reader` in order. The reader must
/// outlive the stream. Destroying the stream stops and joins the decoding thread.
class FrameStream {
 public:
  explicit FrameStream(const DatasetReader& reader, FrameStreamOptions options = {});
  ~FrameStream();
  FrameStream(const FrameStream&) = delete;
  FrameStream& operator=(const FrameStream&) = delete;

  /// The next frame, waiting for it to be decoded; std::nullopt after the last one. An error of
  /// the decoding thread (e.g. a corrupt PNG) is rethrown here after the frames decoded before it,
  /// and the stream then ends.
  std::optional<FrameSet> next();

  /// Number of frames the stream yields in all.
  [[nodiscard]] std::size_t size() const { return end_ - begin_; }

 private:
  void decode_loop();

  const DatasetReader& reader_;
  std::size_t capacity_;
  std::size_t begin_;
  std::size_t end_;

  std::mutex mutex_;
  std::condition_variable frame_ready_;
  std::condition_variable space_free_;
  std::deque<FrameSet> queue_;
  std::exception_ptr error_;
  bool producer_done_ = false;
  bool stopping_ = false;
  std::thread thread_;  // last member: started after everything it uses is constructed
};

}  // namespace vkvio::io
