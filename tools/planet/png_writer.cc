#include "png_writer.h"

#include <png.h>
#include <sys/stat.h>

#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <utility>

namespace planet::tools {
namespace {

using generator::Status;

// Shortened for messages: a file name is user input and may be arbitrarily long.
std::string Quoted(const std::string& name) {
  constexpr size_t kMax = 120;
  return "'" + (name.size() <= kMax ? name : name.substr(0, kMax) + "...") + "'";
}

// libpng reports errors by longjmp; keep everything with a destructor out of this frame.
bool WriteRows(FILE* file, const Image& image, std::string& error) {
  png_structp png = png_create_write_struct(
      PNG_LIBPNG_VER_STRING, &error,
      [](png_structp p, png_const_charp message) {
        *static_cast<std::string*>(png_get_error_ptr(p)) = message;
        png_longjmp(p, 1);
      },
      nullptr);
  if (png == nullptr) {
    error = "out of memory";
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png))) {
    if (error.empty()) error = "out of memory";
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int row = 0; row < image.height; ++row) {
    png_write_row(png, &image.rgb[size_t{3} * image.width * row]);
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

generator::StatusOr<PngFile> PngFile::Open(const std::string& filename) {
  std::FILE* file = std::fopen(filename.c_str(), "wb");
  if (file == nullptr) {
    return Status::InvalidArgument("cannot open " + Quoted(filename) +
                                   " for writing: " + std::strerror(errno));
  }
  struct stat info;
  const bool regular = fstat(fileno(file), &info) == 0 && S_ISREG(info.st_mode);
  return PngFile(file, filename, regular);
}

PngFile::PngFile(PngFile&& other) noexcept
    : file_(std::exchange(other.file_, nullptr)),
      name_(std::move(other.name_)),
      regular_(other.regular_) {}

void PngFile::Remove() const {
  if (regular_) std::remove(name_.c_str());
}

PngFile::~PngFile() { Discard(); }

void PngFile::Discard() {
  if (file_ == nullptr) return;
  std::fclose(std::exchange(file_, nullptr));
  Remove();
}

Status PngFile::Write(const Image& image) {
  if (file_ == nullptr) return Status(generator::StatusCode::kInternal, "PNG file not open");
  std::string error;
  if (!WriteRows(file_, image, error)) {
    Discard();
    return Status(generator::StatusCode::kInternal,
                  "writing " + Quoted(name_) + " failed: " + error);
  }
  const bool closed = std::fclose(std::exchange(file_, nullptr)) == 0;
  if (!closed) {
    const std::string reason = std::strerror(errno);
    Remove();
    return Status(generator::StatusCode::kInternal,
                  "writing " + Quoted(name_) + " failed: " + reason);
  }
  return Status::Ok();
}

}  // namespace planet::tools
