// quadgrasp-client-example [--url URL] [--unit U] [--api-key KEY] [--mass KG] MESH
//
// Plans grasps on a mesh file through a running quadgrasp service (standing on a table:
// support lowest), prints the best one (with --mass, the grip force it needs), then
// plans again by mesh id (served from the server's cache) to show the round trip.
// Exit status: 0 answered, 2 the server refused the request (4xx), 1 anything else.
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <optional>
#include <string_view>

#include "clients/cpp/quadgrasp_client.h"

namespace {

// Help on stdout (status 0), a usage error on stderr (status 2).
int usage(int status) {
  (status == 0 ? std::cout : std::cerr)
      << "usage: quadgrasp-client-example [--url URL] [--unit m|cm|mm|in] [--api-key KEY] "
         "[--mass KG] MESH\n";
  return status;
}

// A number, whatever the locale; nullopt unless the whole text is one.
std::optional<double> mass_of(std::string_view text) {
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return v;
}

std::string vec(const quadgrasp::client::Json& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.4f, %.4f, %.4f]", v[0].get<double>(), v[1].get<double>(),
                v[2].get<double>());
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace quadgrasp::client;
  ClientConfig config;
  if (const char* key = std::getenv("QUADGRASP_API_KEY")) config.api_key = key;
  PlanOptions options;
  options.max_grasps = 5;
  options.support = "lowest";
  std::string path;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--url" && has_value)
      config.url = argv[++i];
    else if (arg == "--unit" && has_value)
      options.unit = argv[++i];
    else if (arg == "--api-key" && has_value)
      config.api_key = argv[++i];
    else if (arg == "--mass" && has_value && mass_of(argv[i + 1]))
      options.object = {{"mass", *mass_of(argv[++i])}};
    else if (arg == "-h" || arg == "--help")
      return usage(0);
    else if (!arg.empty() && arg[0] != '-' && path.empty())
      path = arg;
    else
      return usage(2);
  }
  if (path.empty()) return usage(2);

  try {
    Client client(config);
    const Json answer = client.plan(MeshFile::read(path), options);
    const Json& grasps = answer.at("grasps");
    std::cout << "mesh_id " << answer.at("mesh_id").get<std::string>() << ": " << grasps.size()
              << " grasps from " << answer.at("stats").at("candidates") << " candidates\n";
    for (const Json& w : answer.value("warnings", Json::array()))
      std::cout << "warning: " << w.get<std::string>() << '\n';  // an empty plan's says why
    if (grasps.empty()) {
      std::cout << "no grasp: " << answer.at("stats").dump() << '\n';
      return 0;
    }
    const Json& best = grasps[0];
    const Json& source = best.at("source");
    std::cout << "best grasp: rank " << best.at("rank") << ", source "
              << (source.is_null() ? std::string("none") : source.at("type").get<std::string>())
              << "\n"
              << "  stability_index " << best.at("stability_index").get<double>() << " m, epsilon "
              << best.at("epsilon").get<double>() << ", width " << best.at("width").get<double>()
              << " m\n"
              << "  position " << vec(best.at("pose").at("position")) << " m, approach "
              << vec(best.at("approach")) << ", closing " << vec(best.at("closing")) << "\n";
    if (best.contains("required_grip_force"))  // with --mass, once computed
      std::cout << "  required_grip_force " << best.at("required_grip_force").get<double>()
                << " N per pad for " << answer.at("object").at("mass").get<double>() << " kg\n";
    for (const Json& c : best.at("contacts"))
      std::cout << "  contact " << vec(c.at("position")) << " "
                << c.at("condition").get<std::string>() << ", e_n " << c.at("e_n").get<double>()
                << " m, area " << c.at("area").get<double>() << " m²\n";

    PlanOptions by_id;
    by_id.max_grasps = 1;
    const Json again = client.plan(MeshId{answer.at("mesh_id").get<std::string>()}, by_id);
    std::cout << "again by mesh_id: cached " << (again.at("cached").get<bool>() ? "true" : "false")
              << ", best stability_index "
              << again.at("grasps").at(0).at("stability_index").get<double>() << " m\n";
    return 0;
  } catch (const Error& e) {
    std::cerr << "quadgrasp-client-example: " << e.what();
    if (!e.request_id().empty()) std::cerr << " (request " << e.request_id() << ")";
    std::cerr << '\n';
    return e.client_error() ? 2 : 1;
  } catch (const std::exception& e) {
    std::cerr << "quadgrasp-client-example: " << e.what() << '\n';
    return 1;
  }
}
