#include "worker/outbox.h"

#include <spdlog/spdlog.h>

#include <chrono>

namespace reyes {

Outbox::Outbox(SendBatch send, IsCancelled cancelled, Limits limits)
    : send_(std::move(send)), cancelled_(std::move(cancelled)), limits_(limits) {
  thread_ = std::thread([this] { loop(); });
}

Outbox::~Outbox() { close(); }

void Outbox::push(std::unique_ptr<v1::CompleteBucketRequest> tile, std::function<void()> settled) {
  {
    std::lock_guard lock(mu_);
    queue_.push_back(Item{std::move(tile), std::move(settled)});
  }
  cv_.notify_all();
}

size_t Outbox::pending() const {
  std::lock_guard lock(mu_);
  return queue_.size() + static_cast<size_t>(in_flight_);
}

void Outbox::close() {
  std::unique_lock lock(mu_);
  if (!thread_.joinable()) return;
  closing_ = true;
  cv_.notify_all();
  cv_.wait_for(lock, std::chrono::duration<double>(limits_.drain_seconds),
               [&] { return queue_.empty() && in_flight_ == 0; });
  abandon_ = true;
  cv_.notify_all();
  lock.unlock();
  thread_.join();
  if (!queue_.empty())
    spdlog::warn("event=tiles_abandoned tiles={} (the coordinator did not take them)",
                 queue_.size());
  for (auto& item : queue_) item.settled();
  queue_.clear();
}

std::deque<Outbox::Item> Outbox::take_batch_locked() {
  std::deque<Item> batch;
  size_t bytes = 0;
  while (!queue_.empty() && (int)batch.size() < limits_.max_tiles) {
    size_t n = queue_.front().tile->tile().size();
    if (!batch.empty() && bytes + n > limits_.max_bytes) break;
    bytes += n;
    batch.push_back(std::move(queue_.front()));
    queue_.pop_front();
  }
  return batch;
}

void Outbox::loop() {
  std::unique_lock lock(mu_);
  for (;;) {
    cv_.wait(lock, [&] { return closing_ || abandon_ || !queue_.empty(); });
    if (abandon_ || queue_.empty()) return;
    cv_.wait_for(lock, std::chrono::duration<double>(limits_.linger_seconds), [&] {
      return closing_ || abandon_ || static_cast<int>(queue_.size()) >= limits_.max_tiles;
    });
    std::deque<Item> batch = take_batch_locked();
    const int n = static_cast<int>(batch.size());
    in_flight_ += n;
    lock.unlock();
    std::deque<Item> again = deliver(std::move(batch));
    lock.lock();
    in_flight_ -= n;
    const bool wait = !again.empty();
    for (auto it = again.rbegin(); it != again.rend(); ++it) queue_.push_front(std::move(*it));
    cv_.notify_all();
    if (wait)
      cv_.wait_for(lock, std::chrono::duration<double>(limits_.retry_seconds),
                   [&] { return abandon_; });
  }
}

std::deque<Outbox::Item> Outbox::deliver(std::deque<Item> batch) {
  v1::CompleteBucketsRequest req;
  for (auto& item : batch) req.add_tiles()->Swap(item.tile.get());  // no copy of the pixels
  v1::CompleteBucketsResponse resp;
  const bool answered = send_(req, &resp);
  std::deque<Item> again;
  for (size_t i = 0; i < batch.size(); ++i) {
    Item& item = batch[i];
    item.tile->Swap(req.mutable_tiles(static_cast<int>(i)));
    const bool has_result = answered && static_cast<int>(i) < resp.results_size();
    if (has_result && !resp.results(static_cast<int>(i)).retry()) {
      const auto& r = resp.results(static_cast<int>(i));
      if (!r.accepted() && r.reason() != "duplicate tile (identical)")
        spdlog::warn("event=tile_refused job={} frame={} bucket={} reason=\"{}\"",
                     item.tile->job_id(), item.tile->frame(), item.tile->bucket(), r.reason());
      item.settled();
    } else if (cancelled_(item.tile->lease_id())) {
      item.settled();  // the coordinator has given the bucket to someone else
    } else {
      again.push_back(std::move(item));
    }
  }
  if (!again.empty())
    spdlog::warn("event=tiles_not_delivered tiles={} reason=\"{}\" (sent again)", again.size(),
                 answered ? "the coordinator cannot store them now" : "no answer");
  return again;
}

}  // namespace reyes
