#pragma once
// A fresh folder for one test, removed afterwards.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace reyes::test {

struct TempFolder {
  std::filesystem::path p;
  explicit TempFolder(const std::string& tag) {
    p = std::filesystem::temp_directory_path() / (tag + "_" + std::to_string(::getpid()));
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
  }
  ~TempFolder() { std::filesystem::remove_all(p); }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  void write(const std::string& rel, const std::string& text) const {
    std::filesystem::create_directories((p / rel).parent_path());
    std::ofstream(p / rel) << text;
  }
};

}  // namespace reyes::test
