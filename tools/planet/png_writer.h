// Writing an Image as an 8-bit RGB PNG (libpng).
#pragma once

#include <cstdio>
#include <string>
#include <utility>

#include "planet/generator/status.h"
#include "render.h"

namespace planet::tools {

// A file opened for writing, closed on destruction (so that a long render can fail fast on an
// unwritable path before it starts).
class PngFile {
 public:
  // Errors name the file (shortened) and the system's reason.
  static generator::StatusOr<PngFile> Open(const std::string& filename);
  PngFile(PngFile&& other) noexcept;
  PngFile& operator=(PngFile&&) = delete;
  ~PngFile();

  // Writes `image` and closes the file. On failure a partial regular file is removed. Call once.
  generator::Status Write(const Image& image);
  // Closes and removes the (regular) file, for when there is nothing to write after all.
  void Discard();

 private:
  PngFile(std::FILE* file, std::string name, bool regular)
      : file_(file), name_(std::move(name)), regular_(regular) {}
  void Remove() const;

  std::FILE* file_ = nullptr;
  std::string name_;
  bool regular_ = false;  // only a regular file is removed on failure (never /dev/stdout, say)
};

}  // namespace planet::tools
