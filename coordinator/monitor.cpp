#include "coordinator/monitor.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "common/bundle/blob_store.h"
#include "common/image/tile_codec.h"
#include "coordinator/client_text.h"
#include "coordinator/frame_writer.h"
#include "coordinator/monitor_page.h"

namespace reyes {

namespace {

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += static_cast<char>(c);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "\"";
}

void put_u32(std::string& out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out += static_cast<char>((v >> (8 * i)) & 0xff);
}

}  // namespace

std::string Monitor::metrics() const {
  std::string out;
  const std::vector<JobRec> jobs = jobs_->jobs();
  std::map<std::string, double> by_state;
  for (const char* s : {"analysing", "queued", "running", "done", "failed", "cancelled"})
    by_state[s] = 0;
  double pending = 0, leased = 0, done = 0;
  for (const JobRec& j : jobs) {
    by_state[job_state_name(j.state)] += 1;
    for (const FrameRec& f : j.frames)
      for (const BucketRec& b : f.buckets) {
        if (b.state == BucketState::Pending) ++pending;
        if (b.state == BucketState::Leased) ++leased;
        if (b.state == BucketState::Done) ++done;
      }
  }
  std::vector<std::pair<std::string, double>> states;
  for (const auto& [s, n] : by_state) states.push_back({"state=\"" + s + "\"", n});
  write_metric(out, "reyes_jobs", "gauge", "Jobs by state.", states);
  write_metric(
      out, "reyes_buckets", "gauge", "Buckets of all jobs by state.",
      {{"state=\"pending\"", pending}, {"state=\"leased\"", leased}, {"state=\"done\"", done}});
  write_metric(out, "reyes_leases", "gauge", "Leases held by workers now.",
               {{"", double(jobs_->active_leases())}});
  write_metric(out, "reyes_leases_expired_total", "counter",
               "Leases that expired without their tiles (buckets back to the queue).",
               {{"", double(jobs_->leases_expired_total())}});
  write_metric(out, "reyes_speculative_leases_total", "counter",
               "Buckets leased a second time because their first lease was a straggler.",
               {{"", double(jobs_->speculative_leases_total())}});
  const auto workers = jobs_->workers();
  double suspect = 0, cores = 0;
  for (const auto& w : workers) {
    suspect += w.suspect;
    cores += w.cores;
  }
  write_metric(out, "reyes_workers", "gauge",
               "Registered workers (suspect: sent a tile whose "
               "digest disagreed with another worker's).",
               {{"", double(workers.size())}, {"suspect=\"true\"", suspect}});
  write_metric(out, "reyes_worker_cores", "gauge", "Render threads of all workers.", {{"", cores}});
  write_metric(out, "reyes_buckets_completed_total", "counter",
               "Tiles received from workers, by whether they were taken.",
               {{"accepted=\"true\"", double(counters_->buckets_accepted.load())},
                {"accepted=\"false\"", double(counters_->buckets_rejected.load())}});
  counters_->bucket_seconds.write(out, "reyes_bucket_render_seconds",
                                  "Wall time workers report per bucket.");
  write_metric(out, "reyes_bytes_total", "counter", "Bytes moved, by kind and direction.",
               {{"kind=\"blob\",direction=\"in\"", double(counters_->blob_bytes_in.load())},
                {"kind=\"blob\",direction=\"out\"", double(counters_->blob_bytes_out.load())},
                {"kind=\"tile\",direction=\"in\"", double(counters_->tile_bytes_in.load())},
                {"kind=\"output\",direction=\"out\"", double(counters_->output_bytes_out.load())}});
  return out;
}

std::string Monitor::status_json() const {
  const double now = jobs_->now();
  std::string out = "{\"jobs\": [";
  bool first = true;
  for (const JobRec& j : jobs_->jobs()) {
    out += first ? "" : ", ";
    first = false;
    out += "{\"id\": " + json_string(j.id) + ", \"name\": " + json_string(j.name) +
           ", \"state\": " + json_string(job_state_name(j.state)) +
           ", \"priority\": " + std::to_string(j.priority) +
           ", \"error\": " + json_string(without_data_dir(j.error, data_dir_)) +
           ", \"warnings\": [";
    for (size_t w = 0; w < j.warnings.size(); ++w)
      out += (w ? ", " : "") + json_string(j.warnings[w]);
    out += "], \"makes\": [";
    for (size_t m = 0; m < j.makes.size(); ++m) {
      const MakeRec& mk = j.makes[m];
      out += (m ? ", " : "") + std::string("{\"request\": ") + json_string(mk.spec.request) +
             ", \"where\": " + json_string(mk.spec.where) +
             ", \"output\": " + json_string(mk.spec.output) + ", \"state\": " +
             json_string(mk.state == BucketState::Done ? "made"
                         : mk.lease_id.empty()         ? "waiting"
                                                       : "making") +
             ", \"attempts\": " + std::to_string(mk.attempts) +
             ", \"bytes\": " + std::to_string(mk.made.size) + "}";
    }
    out += "], \"workers_busy\": " + std::to_string(jobs_->workers_busy(j.id)) + ", \"frames\": [";
    for (size_t f = 0; f < j.frames.size(); ++f) {
      const FrameRec& fr = j.frames[f];
      out += (f ? ", " : "") + std::string("{\"index\": ") + std::to_string(f) +
             ", \"number\": " + std::to_string(fr.spec.number) +
             ", \"done\": " + std::to_string(fr.done) +
             ", \"total\": " + std::to_string(fr.bucket_total()) +
             ", \"width\": " + std::to_string(fr.spec.image.width()) +
             ", \"height\": " + std::to_string(fr.spec.image.height()) +
             ", \"written\": " + (fr.written ? "true" : "false") + "}";
    }
    out += "]}";
  }
  out += "], \"workers\": [";
  first = true;
  for (const WorkerRec& w : jobs_->workers()) {
    out += first ? "" : ", ";
    first = false;
    char seen[32];
    std::snprintf(seen, sizeof seen, "%.1f", std::max(0.0, now - w.last_seen));
    out += "{\"id\": " + json_string(w.id) + ", \"name\": " + json_string(w.name) +
           ", \"cores\": " + std::to_string(w.cores) + ", \"seen_seconds_ago\": " + seen +
           ", \"suspect\": " + (w.suspect ? "true" : "false") + "}";
  }
  return out + "]}";
}

std::optional<std::string> Monitor::preview(const std::string& job, int frame, int max_side) const {
  struct Done {
    int bucket;
    std::string digest;
  };
  std::vector<Done> tiles;
  PixelRect image;
  bool found = false;
  jobs_->with_job(job, [&](const JobRec& j, int) {
    if (frame < 0 || frame >= static_cast<int>(j.frames.size())) return;
    found = true;
    const FrameRec& f = j.frames[frame];
    image = f.spec.image;
    for (size_t b = 0; b < f.buckets.size(); ++b)
      if (f.buckets[b].state == BucketState::Done)
        tiles.push_back({static_cast<int>(b), f.buckets[b].tile_digest});
  });
  if (!found || image.empty()) return std::nullopt;
  const int step =
      std::max(1, static_cast<int>(std::ceil(double(std::max(image.width(), image.height())) /
                                             std::max(1, max_side))));
  const int w = (image.width() + step - 1) / step, h = (image.height() + step - 1) / step;
  std::vector<unsigned char> px(size_t(w) * h * 4, 0);
  for (const Done& d : tiles) {
    auto bytes = tiles_->get({job, frame, d.bucket, d.digest});
    if (!bytes) continue;
    std::string err;
    auto tile = decode_tile(*bytes, size_t(image.width()) * image.height(), &err);
    if (!tile) continue;
    const PixelRect& r = tile->rect;
    for (int y = r.y0; y < r.y1; ++y) {
      if ((y - image.y0) % step) continue;
      for (int x = r.x0; x < r.x1; ++x) {
        if ((x - image.x0) % step) continue;
        const float* s = &tile->rgba[(size_t(y - r.y0) * r.width() + (x - r.x0)) * 4];
        unsigned char* o = &px[(size_t((y - image.y0) / step) * w + (x - image.x0) / step) * 4];
        for (int c = 0; c < 4; ++c) {
          // Display encoding (sRGB-like gamma) for colour; alpha as is.
          float v = std::clamp(s[c], 0.0f, 1.0f);
          if (c < 3) v = std::pow(v, 1.0f / 2.2f);
          o[c] = static_cast<unsigned char>(std::lround(v * 255.0f));
        }
        if (o[3] == 0) o[3] = 255;  // rendered but empty: show as black, not as "not yet"
      }
    }
  }
  std::string out = "RGBA";
  put_u32(out, static_cast<uint32_t>(w));
  put_u32(out, static_cast<uint32_t>(h));
  out.append(reinterpret_cast<const char*>(px.data()), px.size());
  return out;
}

void Monitor::install(HttpServer& http, const TokenGate* tokens) const {
  auto guarded = [tokens](HttpServer::Handler h) { return with_token(tokens, std::move(h)); };
  http.route("/metrics", guarded([this](const HttpRequest&) {
               return HttpResponse{200, "text/plain; version=0.0.4; charset=utf-8", metrics()};
             }));
  http.route("/api/status", guarded([this](const HttpRequest&) {
               return HttpResponse{200, "application/json", status_json()};
             }));
  http.route("/api/preview", guarded([this](const HttpRequest& r) {
               auto job = r.params.find("job"), frame = r.params.find("frame");
               if (job == r.params.end() || frame == r.params.end())
                 return HttpResponse{400, "text/plain", "need job and frame"};
               int f = -1;
               try {
                 f = std::stoi(frame->second);
               } catch (...) {
               }
               auto img = preview(job->second, f, 640);
               if (!img) return HttpResponse{404, "text/plain", "no such job or frame"};
               return HttpResponse{200, "application/octet-stream", *img};
             }));
  http.route("/", guarded([](const HttpRequest&) {
               return HttpResponse{200, "text/html; charset=utf-8", kMonitorPage};
             }));
}

}  // namespace reyes
