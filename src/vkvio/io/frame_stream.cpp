// SPDX-License-Identifier: BSD-3-Clause
#include "vkvio/io/frame_stream.hpp"

#include <algorithm>
#include <system_error>
#include <utility>

#include "vkvio/core/error.hpp"

namespace vkvio::io {

std::size_t default_decode_threads() {
  const std::size_t hardware = std::max(1u, std::thread::hardware_concurrency());
  return std::clamp<std::size_t>(hardware / 4, 1, 4);
}

FrameStream::FrameStream(const DatasetReader& reader, FrameStreamOptions options)
    : reader_(reader),
      capacity_(options.capacity),
      begin_(std::min(options.first_frame, reader.frame_timestamps_ns().size())),
      end_(begin_ + std::min(options.max_frames, reader.frame_timestamps_ns().size() - begin_)),
      next_out_(begin_),
      next_claim_(begin_),
      claim_end_(end_) {
  VKVIO_ENSURE(capacity_ > 0, "FrameStream capacity must be at least 1, got {}", capacity_);
  const std::size_t wanted = options.decode_threads > 0 ? options.decode_threads : default_decode_threads();
  // More threads than frames held ahead would only wait, and a short stream needs fewer.
  const std::size_t count = std::max<std::size_t>(1, std::min({wanted, capacity_, end_ - begin_}));
  try {
    for (std::size_t i = 0; i < count; ++i) threads_.emplace_back([this] { decode_loop(); });
  } catch (const std::system_error& e) {
    stop_and_join();  // the destructor does not run for a constructor that throws
    throw make_error("cannot start {} frame decoding threads: {}", count, e.what());
  }
}

FrameStream::~FrameStream() { stop_and_join(); }

void FrameStream::stop_and_join() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  space_free_.notify_all();
  for (std::thread& thread : threads_) {
    if (thread.joinable()) thread.join();
  }
}

void FrameStream::decode_loop() {
  std::unique_lock lock(mutex_);
  while (true) {
    space_free_.wait(lock,
                     [&] { return stopping_ || next_claim_ >= claim_end_ || next_claim_ < next_out_ + capacity_; });
    if (stopping_ || next_claim_ >= claim_end_) break;
    const std::size_t index = next_claim_++;
    slots_.emplace_back();
    lock.unlock();
    Slot decoded;
    try {
      decoded.frame.emplace(reader_.load_frame(index));  // decoded outside the lock, beside the other threads
    } catch (...) {
      decoded.error = std::current_exception();
    }
    lock.lock();
    // Frames are claimed in order and only next() removes slots (from the front, once filled),
    // so this frame's slot is still at index - next_out_.
    Slot& slot = slots_[index - next_out_];
    slot = std::move(decoded);
    // Frames after an error are not decoded: the stream ends at the error.
    if (slot.error) claim_end_ = std::min(claim_end_, index + 1);
    frame_ready_.notify_all();
  }
  lock.unlock();
  frame_ready_.notify_all();
}

std::optional<FrameSet> FrameStream::next() {
  std::unique_lock lock(mutex_);
  if (ended_ || next_out_ >= claim_end_) {
    ended_ = true;
    return std::nullopt;
  }
  // Every frame before claim_end_ is claimed by some thread and ends decoded or failed.
  frame_ready_.wait(lock, [&] { return !slots_.empty() && (slots_.front().frame || slots_.front().error); });
  Slot slot = std::move(slots_.front());
  slots_.pop_front();
  ++next_out_;
  if (slot.error) ended_ = true;
  lock.unlock();
  space_free_.notify_all();
  if (slot.error) std::rethrow_exception(slot.error);
  return std::move(slot.frame);
}

}  // namespace vkvio::io
