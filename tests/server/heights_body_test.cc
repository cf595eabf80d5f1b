// ParseHeightsBody against the document checks it replaced (the route's former code, kept here
// as the reference): the same status, message, level, directions and first malformed entry for
// well-formed bodies, every kind of malformed one, every prefix of a body and random byte edits.
#include "heights_body.h"

#include <gtest/gtest.h>

#include <bit>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

namespace planet::server {
namespace {

using generator::Status;

// What the route computed from nlohmann::json's document before the SAX handler.
HeightsBody ParseWithDocument(const std::string& text, size_t max_directions) {
  const auto body = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  HeightsBody out;
  auto invalid = [&](const std::string& message) {
    out.status = Status::InvalidArgument(message);
    return out;
  };
  if (body.is_discarded())
    return invalid("the body must be JSON: {\"level\":L,\"dirs\":[[x,y,z],...]}");
  if (!body.is_object() || !body.contains("level") || !body.contains("dirs")) {
    return invalid("the body must be {\"level\":L,\"dirs\":[[x,y,z],...]}");
  }
  const auto& level = body["level"];
  if (!level.is_number_integer()) return invalid("level must be an integer");
  const int64_t leaf_level = level.get<int64_t>();
  if (leaf_level < 1 || leaf_level > generator::Path::kMaxLevel) {
    out.status = Status::OutOfRange("level must be between 1 and " +
                                    std::to_string(generator::Path::kMaxLevel));
    return out;
  }
  const auto& dirs = body["dirs"];
  if (!dirs.is_array()) return invalid("dirs must be an array of [x,y,z]");
  out.level = static_cast<int>(leaf_level);
  out.too_many = dirs.size() > max_directions;
  for (size_t i = 0; i < dirs.size() && !out.too_many; ++i) {
    const auto& d = dirs[i];
    if (!d.is_array() || d.size() != 3 || !d[0].is_number() || !d[1].is_number() ||
        !d[2].is_number()) {
      out.malformed = i;
      break;
    }
    out.dirs.push_back({d[0].get<double>(), d[1].get<double>(), d[2].get<double>()});
  }
  return out;
}

void ExpectSameAsDocument(const std::string& text, size_t max_directions = 5) {
  SCOPED_TRACE(text);
  const HeightsBody sax = ParseHeightsBody(text, max_directions);
  const HeightsBody document = ParseWithDocument(text, max_directions);
  ASSERT_EQ(sax.status.code(), document.status.code());
  EXPECT_EQ(sax.status.message(), document.status.message());
  if (!document.status.ok()) return;
  ASSERT_EQ(sax.too_many, document.too_many);
  if (document.too_many) return;  // 413: nothing else is read
  EXPECT_EQ(sax.level, document.level);
  EXPECT_EQ(sax.malformed, document.malformed);
  ASSERT_EQ(sax.dirs.size(), document.dirs.size());
  for (size_t i = 0; i < sax.dirs.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(std::bit_cast<uint64_t>(sax.dirs[i][k]),
                std::bit_cast<uint64_t>(document.dirs[i][k]))
          << "dirs[" << i << "][" << k << "]";
    }
  }
}

const std::vector<std::string> kBodies = {
    // Well-formed, with integers, unsigned, floats, exponents, -0 and extra keys of any shape.
    R"({"level":20,"dirs":[[1,0,0],[0.25,-1e-300,3.5e10],[-0,0,-0.0],[18446744073709551615,2,3]]})",
    R"( { "dirs" : [ [ 1 , 2 , 3 ] ] , "level" : 7 } )",
    R"({"x":{"dirs":5,"level":"no"},"level":3,"y":[[[1]],{"a":[1,2]}],"dirs":[[1,2,3]],"z":null})",
    R"({"level":5,"dirs":[]})",
    // Repeated keys: the last one counts.
    R"({"level":"x","level":4,"dirs":7,"dirs":[[1,2,3],[4,5,6]]})",
    R"({"level":4,"dirs":[[1,2,3]],"dirs":[[0,0]],"level":2.5})",
    R"({"level":4,"dirs":[[0,0]],"dirs":[[4,5,6]]})",
    // Not the object asked for.
    "",
    "not json",
    "[]",
    "[[1,2,3]]",
    "5",
    "\"level\"",
    "null",
    R"({})",
    R"({"dirs":[[0,0,1]]})",
    R"({"level":5})",
    R"([{"level":5,"dirs":[[1,2,3]]}])",
    // level's kinds and range.
    R"({"level":"5","dirs":[[0,0,1]]})",
    R"({"level":5.0,"dirs":[[0,0,1]]})",
    R"({"level":null,"dirs":[]})",
    R"({"level":true,"dirs":[]})",
    R"({"level":[5],"dirs":[]})",
    R"({"level":{"v":5},"dirs":[]})",
    R"({"level":31,"dirs":[[0,0,1]]})",
    R"({"level":0,"dirs":[]})",
    R"({"level":-3,"dirs":[]})",
    R"({"level":-0,"dirs":[]})",
    R"({"level":9223372036854775808,"dirs":[]})",
    R"({"level":18446744073709551616,"dirs":[]})",
    R"({"level":1,"dirs":[[1,1,1]]})",
    R"({"level":30,"dirs":[[1,1,1]]})",
    // dirs' kinds and entries.
    R"({"level":5,"dirs":{}})",
    R"({"level":5,"dirs":"[[1,2,3]]"})",
    R"({"level":5,"dirs":null})",
    R"({"level":5,"dirs":[[0,0]]})",
    R"({"level":5,"dirs":[[0,0,1,2]]})",
    R"({"level":5,"dirs":[[0,0,"1"]]})",
    R"({"level":5,"dirs":[[0,0,null]]})",
    R"({"level":5,"dirs":[[0,0,[1]]]})",
    R"({"level":5,"dirs":[[0,[],1]]})",
    R"({"level":5,"dirs":[[0,{},1]]})",
    R"({"level":5,"dirs":[[0,{"a":[1,2,3]},1],[1,2,3]]})",
    R"({"level":5,"dirs":[[1,2,3],5,[1,2,3]]})",
    R"({"level":5,"dirs":[[1,2,3],{"x":1}]})",
    R"({"level":5,"dirs":[[1,2,3],[[1,2,3]],[4,5,6]]})",
    R"({"level":5,"dirs":[[],[1,2,3]]})",
    R"({"level":5,"dirs":[[1,2,3],[0,0,0],[1,2]]})",
    R"({"level":5,"dirs":[[true,false,1]]})",
    // Limits: more than max_directions (5) entries, well-formed or not.
    R"({"level":5,"dirs":[[1,2,3],[1,2,3],[1,2,3],[1,2,3],[1,2,3]]})",
    R"({"level":5,"dirs":[[1,2,3],[1,2,3],[1,2,3],[1,2,3],[1,2,3],[1,2,3]]})",
    R"({"level":5,"dirs":[[1,2],[1,2,3],[1,2,3],[1,2,3],[1,2,3],[1,2,3]]})",
    R"({"level":5,"dirs":[1,2,3,4,5,6]})",
    // Syntax: overflow, trailing text, comments, bad literals.
    R"({"level":5,"dirs":[[0,0,1e999]]})",
    R"({"level":5,"dirs":[[1,2,3]]} x)",
    R"({"level":5,"dirs":[[1,2,3]]}{})",
    R"({"level":5,/*c*/"dirs":[[1,2,3]]})",
    R"({"level":5,"dirs":[[1,2,3],]})",
    R"({"level":05,"dirs":[]})",
    R"({"level":5,"dirs":[[NaN,1,2]]})",
    "{\"level\":5,\"dirs\":[[1,2,3]]}\n",
};

TEST(ParseHeightsBody, AnswersAsTheDocumentChecksDidForEveryKindOfBody) {
  for (const std::string& body : kBodies) ExpectSameAsDocument(body);
}

TEST(ParseHeightsBody, AnswersAsTheDocumentChecksDidForEveryPrefixOfABody) {
  const std::string body =
      R"({"x":[{"dirs":[1]}],"level":12,"dirs":[[1,-2.5,3e-3],[0,0,[1]],{"a":2},[4,5,6]]})";
  for (size_t n = 0; n <= body.size(); ++n) ExpectSameAsDocument(body.substr(0, n));
}

TEST(ParseHeightsBody, AnswersAsTheDocumentChecksDidAfterRandomByteEdits) {
  const std::string body = kBodies[0];
  const std::string alphabet = "{}[],:\"0123456789.-eE levldirsxtrufanl";
  std::mt19937_64 rng(13);
  for (int round = 0; round < 3000; ++round) {
    std::string edited = body;
    for (int edits = 1 + static_cast<int>(rng() % 3); edits > 0; --edits) {
      edited[rng() % edited.size()] = alphabet[rng() % alphabet.size()];
    }
    ExpectSameAsDocument(edited);
  }
}

TEST(ParseHeightsBody, ReadsLevelAndEveryDirectionOfAWellFormedBody) {
  const HeightsBody body = ParseHeightsBody(R"({"level":20,"dirs":[[1,0,0],[0.5,-2,3e-5]]})", 10);
  ASSERT_TRUE(body.status.ok());
  EXPECT_FALSE(body.too_many);
  EXPECT_EQ(body.level, 20);
  EXPECT_EQ(body.malformed, HeightsBody::kNone);
  ASSERT_EQ(body.dirs.size(), 2u);
  EXPECT_EQ(body.dirs[1], (generator::Vec3d{0.5, -2, 3e-5}));
}

}  // namespace
}  // namespace planet::server
