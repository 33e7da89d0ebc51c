// The form a segmentation takes in the shared store, and the checks on reading it.
//
// Loading one costs a few milliseconds where computing it costs ~120 ms for 19k faces
// (README, "Several replicas"), so a replica that did not segment a mesh builds only
// its planning structures. The value names what it is the segmentation of (mesh id,
// face and vertex counts, levels) and ends with the SHA-256 of everything before it.
//
// Nothing read is trusted: decode_stored_segmentation() returns nullopt unless the
// digest matches (a value cut short or changed), the value is for this mesh and these
// levels, and it is well formed for the mesh: every level's clusters partition its
// faces, every index is in range and sorted, every number that must be finite is, and
// the boundaries name clusters that exist. What it cannot check is that the clusters
// are the ones segment() would have made: a party that can write to the Redis could
// make a replica plan on another valid segmentation of the same mesh, which is why the
// store must be private (a password, a network only the replicas reach; README).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/mesh.h"
#include "core/segmentation/segmentation.h"

namespace quadgrasp::server {

std::string encode_stored_segmentation(const Segmentation& segmentation, const ImportedMesh& mesh,
                                       const std::string& levels_key);

std::optional<Segmentation> decode_stored_segmentation(std::string_view value,
                                                       const ImportedMesh& mesh,
                                                       const std::string& levels_key,
                                                       const std::vector<double>& levels,
                                                       std::string* why);

}  // namespace quadgrasp::server
