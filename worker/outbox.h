#pragma once
// Rendered tiles on their way to the coordinator, sent in batches by one thread.
// A tile stays here until the coordinator has answered for it (accepted or refused), until
// its lease is cancelled, or until the outbox is closed; then its `settled` callback runs,
// which is how the worker knows a lease is fully delivered and can stop heartbeating it.
// Tiles the coordinator could not store for now (retry) wait and go again.
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "reyes/v1/farm.pb.h"

namespace reyes {

class Outbox {
 public:
  // One call: true when the coordinator answered (one result per tile, in order).
  using SendBatch =
      std::function<bool(const v1::CompleteBucketsRequest&, v1::CompleteBucketsResponse*)>;
  using IsCancelled = std::function<bool(const std::string& lease_id)>;
  struct Limits {
    int max_tiles = 64;           // per call
    size_t max_bytes = 8u << 20;  // per call (well under the message limit)
    double retry_seconds = 1.0;   // wait before sending a batch again
    // A batch waits this long for more tiles before it goes (unless full or closing): one
    // call, one commit on the coordinator for the tiles of a few milliseconds.
    double linger_seconds = 0.005;
    double drain_seconds = 60.0;  // close() gives up on undelivered tiles after this
  };

  Outbox(SendBatch send, IsCancelled cancelled, Limits limits);
  Outbox(SendBatch send, IsCancelled cancelled)
      : Outbox(std::move(send), std::move(cancelled), {}) {}
  ~Outbox();
  Outbox(const Outbox&) = delete;
  Outbox& operator=(const Outbox&) = delete;

  void push(std::unique_ptr<v1::CompleteBucketRequest> tile, std::function<void()> settled);
  // Waits (bounded by drain_seconds) until every tile is settled, then stops the thread;
  // tiles still here are settled undelivered.
  void close();
  size_t pending() const;

 private:
  struct Item {
    std::unique_ptr<v1::CompleteBucketRequest> tile;
    std::function<void()> settled;
  };
  void loop();
  std::deque<Item> take_batch_locked();
  // Sends one batch; returns the tiles to send again.
  std::deque<Item> deliver(std::deque<Item> batch);

  SendBatch send_;
  IsCancelled cancelled_;
  Limits limits_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Item> queue_;
  int in_flight_ = 0;
  bool closing_ = false;  // no more tiles will come: leave once all are settled
  bool abandon_ = false;  // leave now
  std::thread thread_;
};

}  // namespace reyes
