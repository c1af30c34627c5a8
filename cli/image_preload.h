#pragma once
// A render writes its displays through OpenImageIO, whose loading takes ~0.3 s
// (common/image/oiio_module.h): `reyes render --local` loads it on a thread of its own from
// the start, so that the time overlaps parsing instead of following the render.
//
// The embedded farm does not: loading holds the dynamic loader's lock, which every thread
// being created waits for, and the farm starts its gRPC and worker threads at once (its
// coordinator listened 0.4 s late). Loaded later, while both cores render, it cost 3.5% more
// wall time than loading it when the frame is written (paired runs, the terrain scene).
#include <exception>
#include <thread>

#include "common/image/oiio_module.h"

namespace reyes {

class ImageModulePreload {
 public:
  ImageModulePreload()
      : thread_([] {
          try {
            oiio();
          } catch (const std::exception&) {  // the first write reports it
          }
        }) {}
  ~ImageModulePreload() { thread_.join(); }
  ImageModulePreload(const ImageModulePreload&) = delete;
  ImageModulePreload& operator=(const ImageModulePreload&) = delete;

 private:
  std::thread thread_;
};

}  // namespace reyes
