// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/frame_stream.hpp"

#include <algorithm>
#include <utility>

#include "vkvio/core/error.hpp"

namespace vkvio::io {

FrameStream::FrameStream(const DatasetReader& reader, FrameStreamOptions options)
    : reader_(reader),
      capacity_(options.capacity),
      begin_(std::min(options.first_frame, reader.frame_timestamps_ns().size())),
      end_(begin_ + std::min(options.max_frames, reader.frame_timestamps_ns().size() - begin_)) {
  VKVIO_ENSURE(capacity_ > 0, "FrameStream capacity must be at least 1, got {}", capacity_);
  thread_ = std::thread([this] { decode_loop(); });
}

FrameStream::~FrameStream() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  space_free_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void FrameStream::decode_loop() {
  try {
    for (std::size_t index = begin_; index < end_; ++index) {
      {
        std::unique_lock lock(mutex_);
        space_free_.wait(lock, [&] { return stopping_ || queue_.size() < capacity_; });
        if (stopping_) break;
      }
      FrameSet frame = reader_.load_frame(index);  // decoded outside the lock
      {
        std::lock_guard lock(mutex_);
        queue_.push_back(std::move(frame));
      }
      frame_ready_.notify_one();
    }
  } catch (...) {
    std::lock_guard lock(mutex_);
    error_ = std::current_exception();
  }
  {
    std::lock_guard lock(mutex_);
    producer_done_ = true;
  }
  frame_ready_.notify_all();
}

std::optional<FrameSet> FrameStream::next() {
  std::unique_lock lock(mutex_);
  frame_ready_.wait(lock, [&] { return !queue_.empty() || producer_done_; });
  if (!queue_.empty()) {
    FrameSet frame = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    space_free_.notify_one();
    return frame;
  }
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  return std::nullopt;
}

}  // namespace vkvio::io
