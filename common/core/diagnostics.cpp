#include "common/core/diagnostics.h"

#include <spdlog/spdlog.h>

namespace reyes {

void Diagnostics::warn(const std::string& message) {
  std::lock_guard lock(mu_);
  warnings_.push_back(message);
  if (!quiet_) spdlog::warn("{}", message);
}

void Diagnostics::warn_once(const std::string& key, const std::string& message) {
  {
    std::lock_guard lock(mu_);
    if (!seen_.insert(key).second) return;
  }
  warn(message);
}

std::vector<std::string> Diagnostics::warnings() const {
  std::lock_guard lock(mu_);
  return warnings_;
}

}  // namespace reyes
