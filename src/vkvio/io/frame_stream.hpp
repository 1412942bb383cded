// SPDX-License-Identifier: BSD-3-Clause
// Decodes a dataset's frames ahead of their consumer on background threads, so PNG (or bag)
// decoding overlaps with tracking and never bounds a run, while holding at most `capacity` frames
// (decoded or being decoded) in memory. Several threads decode consecutive frames at once; the
// frames still come out in order, and an error still comes after every frame before it.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "vkvio/core/frame_set.hpp"
#include "vkvio/io/dataset_reader.hpp"

namespace vkvio::io {

struct FrameStreamOptions {
  std::size_t capacity = 8;                                          ///< frames decoded or being decoded ahead, at most
  std::size_t first_frame = 0;                                       ///< index of the first frame to yield
  std::size_t max_frames = std::numeric_limits<std::size_t>::max();  ///< stop after this many
  /// Threads decoding frames at once; 0 = automatic (default_decode_threads()). At most `capacity`
  /// of them do work.
  std::size_t decode_threads = 0;
};

/// The automatic decode thread count: one per four hardware threads, 1 to 4. One frame of a
/// stereo rig (two 752×480 PNGs, decoded side by side by the reader) takes a few ms on one core,
/// which is more than a GPU frontend and a fast backend take per frame; two or more threads keep
/// the reader ahead on a machine with cores to spare, and one stays on a small machine.
[[nodiscard]] std::size_t default_decode_threads();

/// Yields frames [first_frame, first_frame + max_frames) of `reader` in order. The reader must
/// outlive the stream, and its load_frame() must be safe to call from several threads at once (all
/// of io's readers are). Destroying the stream stops and joins the decoding threads.
class FrameStream {
 public:
  /// Throws vkvio::Error for a zero capacity or when the threads cannot be started.
  explicit FrameStream(const DatasetReader& reader, FrameStreamOptions options = {});
  ~FrameStream();
  FrameStream(const FrameStream&) = delete;
  FrameStream& operator=(const FrameStream&) = delete;

  /// The next frame, waiting for it to be decoded; std::nullopt after the last one. An error of
  /// a decoding thread (e.g. a corrupt PNG) is rethrown here after the frames before it, and the
  /// stream then ends.
  std::optional<FrameSet> next();

  /// Number of frames the stream yields in all.
  [[nodiscard]] std::size_t size() const { return end_ - begin_; }
  /// Threads decoding.
  [[nodiscard]] std::size_t decode_threads() const { return threads_.size(); }

 private:
  /// One frame claimed by a decoding thread: empty until it is decoded or failed.
  struct Slot {
    std::optional<FrameSet> frame;
    std::exception_ptr error;
  };

  void decode_loop();
  void stop_and_join();

  const DatasetReader& reader_;
  std::size_t capacity_;
  std::size_t begin_;
  std::size_t end_;

  std::mutex mutex_;
  std::condition_variable frame_ready_;
  std::condition_variable space_free_;
  std::deque<Slot> slots_;      ///< frames [next_out_, next_claim_), claimed in order
  std::size_t next_out_ = 0;    ///< the frame next() returns next
  std::size_t next_claim_ = 0;  ///< the frame the next free thread decodes
  std::size_t claim_end_ = 0;   ///< no frame from here on is claimed (end_, or just past an error)
  bool ended_ = false;          ///< next() returned the error or the last frame
  bool stopping_ = false;
  std::vector<std::thread> threads_;  // last member: started after everything it uses is constructed
};

}  // namespace vkvio::io
