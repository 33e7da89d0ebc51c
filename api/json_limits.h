// Parsing an untrusted JSON request body under limits, before any DOM is built from it.
//
// nlohmann::json's DOM parser accepts any nesting depth and any number of values, and a
// mesh sent as `vertices` / `faces` arrays costs ~100 bytes of DOM per vertex. This
// parser is a SAX handler that builds the DOM itself and stops at the first problem:
//  - nesting deeper than max_depth (arrays and objects);
//  - more than max_values values outside packed arrays (see below);
//  - a number that is not finite (1e999 overflows to inf; NaN and Infinity are not JSON
//    and fail as syntax errors);
//  - any syntax error, with nlohmann's line and column.
// Packed arrays: an array that is the value of a key named "vertices" must be rows of 3
// numbers, of "faces" rows of 3 integers in [0, 2³¹). They are stored in the DOM as one
// binary value (24 bytes per vertex: float64 x y z; 12 per face: int32 i j k, native
// byte order) with the subtypes below; packed_vertices() / packed_faces() read them
// back. Anything else in such an array is an error naming the entry ("mesh.faces[7][1]:
// must be an integer vertex index").
// Every error throws InputError(invalid_argument) with one readable line.
#pragma once

#include <cstddef>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "api/json_geometry.h"
#include "core/common/mesh.h"

namespace quadgrasp::api {

struct JsonLimits {
  size_t max_depth = 32;        // a request needs 5 (obstacles[i].pose.position[k])
  size_t max_values = 100'000;  // values outside packed arrays
};

constexpr std::uint64_t kPackedVerticesSubtype = 0x76;  // 'v'
constexpr std::uint64_t kPackedFacesSubtype = 0x66;     // 'f'

Json parse_request_json(std::string_view text, const JsonLimits& limits = {});

// The rows of a packed array, or nullopt when j is not one of that kind.
std::optional<std::vector<Eigen::Vector3d>> packed_vertices(const Json& j);
std::optional<std::vector<Face>> packed_faces(const Json& j);

}  // namespace quadgrasp::api
