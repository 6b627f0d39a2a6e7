#include "encode_thread.hpp"

#include <exception>

namespace formsim::ui {

EncodeThread::EncodeThread(std::unique_ptr<Mp4Encoder> encoder, cv::Size size)
    : encoder_(std::move(encoder)) {
  for (auto& slot : slots_) slot.create(size, CV_8UC3);  // no allocation per frame
  thread_ = std::thread([this] { run(); });
}

EncodeThread::~EncodeThread() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    abort_ = true;
  }
  changed_.notify_all();
  thread_.join();
}

void EncodeThread::push(const cv::Mat& bgr) {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [this] { return count_ < kSlots; });
  if (error_) return;
  // The encoder thread does not touch the slot past the queue until count_
  // grows, so the copy runs unlocked.
  cv::Mat& slot = slots_[static_cast<std::size_t>((head_ + count_) % kSlots)];
  lock.unlock();
  bgr.copyTo(slot);
  lock.lock();
  ++count_;
  lock.unlock();
  changed_.notify_all();
}

void EncodeThread::run() {
  std::unique_lock lock(mutex_);
  for (;;) {
    changed_.wait(lock, [this] { return count_ > 0 || closing_ || abort_; });
    if (abort_ || count_ == 0) return;  // abandoned, or closing with nothing queued
    const cv::Mat& slot = slots_[static_cast<std::size_t>(head_)];
    const bool failed = error_.has_value();
    lock.unlock();
    std::optional<std::string> why;
    if (!failed) {
      try {
        encoder_->encode(slot.data, slot.step);
      } catch (const std::exception& e) {
        why = e.what();
      }
    }
    lock.lock();
    if (why) error_ = std::move(why);
    head_ = (head_ + 1) % kSlots;
    --count_;
    changed_.notify_all();
  }
}

void EncodeThread::finish() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  changed_.notify_all();
  thread_.join();
  if (error_) throw Mp4Error(*error_);
  encoder_->finish();
}

}  // namespace formsim::ui
