// ParseHeightsBody: a SAX handler for nlohmann::json's parser that follows only the paths that
// matter (the root object's "level" and "dirs", and dirs' entries) and skips everything else by
// counting depth. The checks after parsing are those the route made on the document, in the
// same order, so every answer (status and message) is the same.
#include "heights_body.h"

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

namespace planet::server {
namespace {

using generator::Status;

class HeightsSax {
 public:
  using Json = nlohmann::json;

  explicit HeightsSax(size_t max_directions) : max_directions_(max_directions) {}

  bool null() { return Scalar(Kind::kOther, 0, 0); }
  bool boolean(bool) { return Scalar(Kind::kOther, 0, 0); }
  bool number_integer(Json::number_integer_t v) {
    return Scalar(Kind::kInteger, static_cast<double>(v), v);
  }
  bool number_unsigned(Json::number_unsigned_t v) {
    // Past int64 the level is out of range either way.
    const auto max = static_cast<uint64_t>(std::numeric_limits<int64_t>::max());
    return Scalar(Kind::kInteger, static_cast<double>(v), static_cast<int64_t>(std::min(v, max)));
  }
  bool number_float(Json::number_float_t v, const Json::string_t&) {
    return Scalar(Kind::kFloat, v, 0);
  }
  bool string(Json::string_t&) { return Scalar(Kind::kOther, 0, 0); }
  bool binary(Json::binary_t&) { return Scalar(Kind::kOther, 0, 0); }
  bool start_object(size_t) { return Start(false); }
  bool start_array(size_t) { return Start(true); }
  bool end_object() { return End(); }
  bool end_array() { return End(); }
  bool key(Json::string_t& name) {
    if (depth_ == 1 && root_is_object_) {
      key_ = name == "level" ? Key::kLevel : (name == "dirs" ? Key::kDirs : Key::kOther);
    }
    return true;
  }
  bool parse_error(size_t, const std::string&, const nlohmann::detail::exception&) { return false; }

  // The document's checks, in the route's order.
  HeightsBody Finish() && {
    HeightsBody out;
    auto invalid = [&](const char* message) {
      out.status = Status::InvalidArgument(message);
      return std::move(out);
    };
    if (!root_is_object_ || !has_level_ || !has_dirs_) {
      return invalid("the body must be {\"level\":L,\"dirs\":[[x,y,z],...]}");
    }
    if (!level_is_integer_) return invalid("level must be an integer");
    if (level_ < 1 || level_ > generator::Path::kMaxLevel) {
      out.status = Status::OutOfRange("level must be between 1 and " +
                                      std::to_string(generator::Path::kMaxLevel));
      return out;
    }
    if (!dirs_is_array_) return invalid("dirs must be an array of [x,y,z]");
    out.level = static_cast<int>(level_);
    out.too_many = count_ > max_directions_;
    out.dirs = std::move(dirs_);
    out.malformed = malformed_;
    return out;
  }

 private:
  enum class Kind { kInteger, kFloat, kOther };
  enum class Key { kLevel, kDirs, kOther };

  bool TopLevelValue() const { return depth_ == 1 && root_is_object_; }

  // A value of the root object's current key: a scalar, or (container) an array or object.
  void KeyValue(Kind kind, int64_t integer, bool is_array) {
    if (key_ == Key::kLevel) {
      has_level_ = true;
      level_is_integer_ = kind == Kind::kInteger;
      level_ = integer;
    } else if (key_ == Key::kDirs) {
      has_dirs_ = true;
      dirs_is_array_ = is_array;
      in_dirs_ = is_array;
      dirs_.clear();
      count_ = 0;
      malformed_ = HeightsBody::kNone;
    }
  }

  void Malformed() {
    if (malformed_ == HeightsBody::kNone) malformed_ = count_;
  }

  bool Scalar(Kind kind, double number, int64_t integer) {
    if (depth_ == 0) {
      root_is_object_ = false;
    } else if (TopLevelValue()) {
      KeyValue(kind, integer, false);
    } else if (depth_ == 2 && in_dirs_) {
      Malformed();  // an entry that is not an array
      ++count_;
    } else if (depth_ == 3 && in_entry_) {
      if (kind == Kind::kOther) entry_is_bad_ = true;
      if (components_ < 3) entry_[components_] = number;
      ++components_;
    }
    return true;
  }

  bool Start(bool is_array) {
    if (depth_ == 0) {
      root_is_object_ = !is_array;
    } else if (TopLevelValue()) {
      KeyValue(Kind::kOther, 0, is_array);
    } else if (depth_ == 2 && in_dirs_) {
      if (is_array) {
        in_entry_ = true;
        entry_is_bad_ = false;
        components_ = 0;
      } else {
        Malformed();
        ++count_;
      }
    } else if (depth_ == 3 && in_entry_) {
      entry_is_bad_ = true;  // a component that is an array or object
      ++components_;
    }
    ++depth_;
    return true;
  }

  bool End() {
    --depth_;
    if (depth_ == 2 && in_entry_) {
      if (entry_is_bad_ || components_ != 3) {
        Malformed();
      } else if (malformed_ == HeightsBody::kNone && dirs_.size() < max_directions_) {
        dirs_.push_back(entry_);
      }
      ++count_;
      in_entry_ = false;
    } else if (depth_ == 1 && in_dirs_) {
      in_dirs_ = false;
    }
    return true;
  }

  const size_t max_directions_;
  size_t depth_ = 0;  // containers open
  bool root_is_object_ = false;
  Key key_ = Key::kOther;  // the root object's key whose value comes next
  bool has_level_ = false, level_is_integer_ = false;
  int64_t level_ = 0;
  bool has_dirs_ = false, dirs_is_array_ = false;
  bool in_dirs_ = false;   // dirs' array is open (its entries are at depth 2)
  bool in_entry_ = false;  // an entry's array is open (its components are at depth 3)
  bool entry_is_bad_ = false;
  size_t components_ = 0;
  generator::Vec3d entry_{};
  size_t count_ = 0;  // dirs' entries so far
  size_t malformed_ = HeightsBody::kNone;
  std::vector<generator::Vec3d> dirs_;
};

}  // namespace

HeightsBody ParseHeightsBody(std::string_view body, size_t max_directions) {
  HeightsSax sax(max_directions);
  bool parsed = false;
  try {
    parsed = nlohmann::json::sax_parse(body, &sax, nlohmann::json::input_format_t::json,
                                       /*strict=*/true, /*ignore_comments=*/false);
  } catch (...) {
    parsed = false;
  }
  if (!parsed) {
    HeightsBody out;
    out.status =
        Status::InvalidArgument("the body must be JSON: {\"level\":L,\"dirs\":[[x,y,z],...]}");
    return out;
  }
  return std::move(sax).Finish();
}

}  // namespace planet::server
