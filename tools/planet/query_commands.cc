// planet height, raycast and lattice: the HTTP API's queries answered locally, in the same JSON
// (proto/query_json.h) and lattice formats (proto/lattice_format.h).
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "planet/generator/lattice.h"
#include "planet/generator/surface.h"
#include "planet/proto/lattice_format.h"
#include "planet/proto/query_json.h"

namespace planet::tools {
namespace {

using generator::Planet;
using generator::Status;

int PrintLine(const std::string& json) {
  std::cout << json << '\n' << std::flush;
  return 0;
}

}  // namespace

int RunHeight(const HeightOptions& options) {
  auto planet = Planet::Create(options.planet);
  if (!planet.ok()) return ReportError(planet.status());
  auto dir = proto::ParseTriple(options.dir, "dir");
  if (!dir.ok()) return ReportError(dir.status());
  auto surface = generator::SurfaceAt(*planet, *dir, options.level);
  if (!surface.ok()) return ReportError(surface.status());
  return PrintLine(proto::SurfacePointJson(*surface));
}

int RunRaycast(const RaycastOptions& options) {
  auto planet = Planet::Create(options.planet);
  if (!planet.ok()) return ReportError(planet.status());
  auto origin = proto::ParseTriple(options.origin, "origin");
  if (!origin.ok()) return ReportError(origin.status());
  auto dir = proto::ParseTriple(options.dir, "dir");
  if (!dir.ok()) return ReportError(dir.status());
  auto hit = generator::Raycast(*planet, *origin, *dir, options.level, options.max_distance);
  if (!hit.ok()) return ReportError(hit.status());
  return PrintLine(proto::RayHitJson(*hit));
}

int RunLattice(const LatticeOptions& options) {
  auto planet = Planet::Create(options.planet);
  if (!planet.ok()) return ReportError(planet.status());
  auto lattice = generator::BuildLattice(*planet, options.level);
  if (!lattice.ok()) return ReportError(lattice.status());
  const std::string bytes = options.format == "bin"
                                ? proto::EncodeLatticeBinary(*lattice, options.planet)
                                : proto::EncodeLatticeJson(*lattice, options.planet);
  std::ofstream out(options.output, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) return ReportError(Status::InvalidArgument("cannot write the output file"));
  const nlohmann::ordered_json facts = {{"file", options.output},
                                        {"format", options.format},
                                        {"level", lattice->level},
                                        {"vertices", lattice->vertices.size()},
                                        {"bytes", bytes.size()}};
  return PrintLine(facts.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace));
}

}  // namespace planet::tools
