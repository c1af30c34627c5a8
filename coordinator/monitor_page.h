#pragma once
// The web monitor's single page: jobs, workers, per-frame progress and a live preview of
// the selected frame, polled from /api/status and /api/preview.
namespace reyes {
extern const char kMonitorPage[];
}
