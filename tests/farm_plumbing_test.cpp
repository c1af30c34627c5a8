// The farm's plumbing between the renders: where accepted tiles are kept (TileStore), how the
// coordinator's waits wake (JobManager), how a worker's tiles are batched (Outbox).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include "coordinator/job_manager.h"
#include "coordinator/tile_store.h"
#include "worker/outbox.h"

namespace reyes {
namespace {

using std::chrono::milliseconds;
using Clock = std::chrono::steady_clock;

std::filesystem::path fresh_dir(const char* name) {
  auto d = std::filesystem::temp_directory_path() /
           (std::string(name) + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  return d;
}

TEST(TileStore, FilesKeepTilesWhereARestartFindsThem) {
  const auto dir = fresh_dir("tile-store-files");
  const TileKey key{"j1", 2, 7, std::string(64, 'a')};
  {
    TileStore store(dir, TileStore::Kind::Files, false);
    EXPECT_FALSE(store.has(key));
    int err = 0;
    ASSERT_TRUE(store.put(key, "tile bytes", &err));
    store.frame_written("j1", 2);  // files stay: the job's record of what was rendered
  }
  TileStore again(dir, TileStore::Kind::Files, false);  // as after a restart
  EXPECT_TRUE(again.has(key));
  EXPECT_EQ(again.get(key).value_or(""), "tile bytes");
  EXPECT_TRUE(std::filesystem::is_regular_file(TileStore::file_path(dir, key)));
  std::filesystem::remove_all(dir);
}

Tile solid_tile(const PixelRect& r, float v) {
  Tile t;
  t.rect = r;
  t.rgba.assign(t.pixels() * 4, v);
  t.z.assign(t.pixels(), 1.0f);
  return t;
}

TEST(TileStore, MemoryPlacesAcceptedTilesIntoTheFrameAndFreesItOnceWritten) {
  const auto dir = fresh_dir("tile-store-memory");
  TileStore store(dir, TileStore::Kind::Memory, false);
  int err = 0;
  EXPECT_TRUE(store.put({"j1", 0, 0, "d"}, "bytes", &err));  // nothing kept before acceptance
  EXPECT_FALSE(store.has({"j1", 0, 0, "d"}));
  int images_made = 0;
  auto make = [&] {
    ++images_made;
    return FrameImage(PixelRect{0, 0, 4, 2});
  };
  EXPECT_EQ(store.frame_image("j1", 0), nullptr);
  store.place("j1", 0, solid_tile({0, 0, 2, 2}, 0.25f), make);
  store.place("j1", 0, solid_tile({2, 0, 4, 2}, 0.75f), make);
  store.place("j1", 1, solid_tile({0, 0, 2, 2}, 0.5f), [] { return FrameImage({0, 0, 2, 2}); });
  EXPECT_EQ(images_made, 1);  // one image for the frame, made by its first tile
  const FrameImage* image = store.frame_image("j1", 0);
  ASSERT_NE(image, nullptr);
  EXPECT_EQ(image->rgba()[0], 0.25f);            // pixel (0, 0)
  EXPECT_EQ(image->rgba()[(4 + 3) * 4], 0.75f);  // pixel (3, 1)
  store.frame_written("j1", 0);
  EXPECT_EQ(store.frame_image("j1", 0), nullptr);
  store.place("j1", 0, solid_tile({0, 0, 2, 2}, 1.0f), make);  // a late duplicate
  EXPECT_EQ(store.frame_image("j1", 0), nullptr);
  EXPECT_NE(store.frame_image("j1", 1), nullptr);        // other frames keep theirs
  EXPECT_FALSE(std::filesystem::exists(dir / "tiles"));  // nothing on disk
}

std::vector<FrameSpec> one_frame() {
  FrameSpec f;
  f.number = 1;
  f.image = {0, 0, 32, 16};
  f.bucket_w = f.bucket_h = 16;
  return {f};
}

struct Waits : ::testing::Test {
  std::unique_ptr<JobManager> jm;
  void SetUp() override {
    jm = std::make_unique<JobManager>(
        SchedulerConfig{}, nullptr, [] { return 1000.0; }, "v");
  }
};

TEST_F(Waits, AnIdleLeaseWaitEndsWhenAJobIsAnalysed) {
  const std::string job = jm->submit_analysing("j", 0, {}, 0, "");
  const unsigned long long seen = jm->work_added();
  std::thread analyse([&] {
    std::this_thread::sleep_for(milliseconds(50));
    jm->analysed(job, one_frame(), "", {});
  });
  const auto t0 = Clock::now();
  jm->wait_work(seen, milliseconds(5000));
  const auto waited = Clock::now() - t0;
  analyse.join();
  EXPECT_NE(jm->work_added(), seen);
  EXPECT_LT(waited, milliseconds(2500));  // woken by the analysis, not by the bound
}

TEST_F(Waits, AFrameWaitEndsWithTheFramesLastTile) {
  const std::string job = jm->submit("j", 0, {}, 0, one_frame(), "");
  std::string err;
  const std::string w = jm->register_worker("a", "v", 1, &err);
  auto g = jm->lease(w, 10, nullptr);
  ASSERT_TRUE(g);
  ASSERT_EQ(g->buckets.size(), 2u);
  const unsigned long long seen = jm->wait_frame_complete(0, milliseconds(0));
  EXPECT_TRUE(jm->complete(w, g->lease_id, job, 0, 0, "d0").accepted);
  EXPECT_EQ(jm->wait_frame_complete(seen, milliseconds(0)), seen);  // half a frame: no
  std::vector<TileDelivery> last{{w, g->lease_id, job, 0, 1, "d1", {}}};
  const auto results = jm->complete_all(last);
  ASSERT_EQ(results.size(), 1u);
  EXPECT_TRUE(results[0].frame_complete);
  EXPECT_EQ(jm->wait_frame_complete(seen, milliseconds(0)), seen + 1);
  EXPECT_EQ(jm->frames_to_write().size(), 1u);
}

TEST_F(Waits, StoppingEndsEveryWaitAtOnce) {
  jm->stop_waits();
  const auto t0 = Clock::now();
  jm->wait_work(jm->work_added(), milliseconds(5000));
  jm->wait_change(jm->generation(), milliseconds(5000));
  jm->wait_frame_complete(jm->wait_frame_complete(0, milliseconds(0)), milliseconds(5000));
  EXPECT_LT(Clock::now() - t0, milliseconds(2500));
}

std::unique_ptr<v1::CompleteBucketRequest> tile(int bucket) {
  auto t = std::make_unique<v1::CompleteBucketRequest>();
  t->set_bucket(bucket);
  t->set_tile(std::string(100, 'x'));
  return t;
}

TEST(Outbox, TilesOfAFewMillisecondsGoInOneCallAndCloseSendsAtOnce) {
  std::atomic<int> calls{0}, tiles{0}, settled{0};
  auto send = [&](const v1::CompleteBucketsRequest& req, v1::CompleteBucketsResponse* resp) {
    ++calls;
    tiles += req.tiles_size();
    for (int i = 0; i < req.tiles_size(); ++i) resp->add_results()->set_accepted(true);
    return true;
  };
  Outbox::Limits limits;
  limits.linger_seconds = 2.0;  // long, so the batch is certain; close() must not wait it out
  Outbox box(
      send, [](const std::string&) { return false; }, limits);
  for (int b = 0; b < 5; ++b) box.push(tile(b), [&] { ++settled; });
  const auto t0 = Clock::now();
  box.close();
  EXPECT_LT(Clock::now() - t0, milliseconds(1500));
  EXPECT_EQ(tiles.load(), 5);
  EXPECT_EQ(settled.load(), 5);
  EXPECT_EQ(calls.load(), 1);
}

TEST(Outbox, AFullBatchGoesWithoutLingering) {
  std::atomic<int> calls{0};
  auto send = [&](const v1::CompleteBucketsRequest& req, v1::CompleteBucketsResponse* resp) {
    ++calls;
    for (int i = 0; i < req.tiles_size(); ++i) resp->add_results()->set_accepted(true);
    return true;
  };
  Outbox::Limits limits;
  limits.linger_seconds = 30.0;
  limits.max_tiles = 3;
  Outbox box(
      send, [](const std::string&) { return false; }, limits);
  std::atomic<int> settled{0};
  for (int b = 0; b < 3; ++b) box.push(tile(b), [&] { ++settled; });
  for (int i = 0; i < 200 && settled.load() < 3; ++i) std::this_thread::sleep_for(milliseconds(10));
  EXPECT_EQ(settled.load(), 3);  // sent long before the linger would have ended
  EXPECT_EQ(calls.load(), 1);
  box.close();
}

}  // namespace
}  // namespace reyes
