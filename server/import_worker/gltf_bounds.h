// What assimp 5.2's glTF 2 loader does not check in a GLB, checked before it runs (in the
// quadgrasp-import worker, beside assimp): every accessor's elements lie inside its
// buffer view, every buffer view inside its buffer, and the one buffer read (the BIN
// chunk: a GLB's only buffer here) is as long as it says. Without it an accessor whose
// byteOffset reaches one byte past its view makes assimp memcpy past the end of its heap
// copy of the chunk (found by tests/fuzz/assimp_fuzz.cc: assimp's own BoxWithInfinites.glb
// with one byteOffset changed; kept in tests/fuzz/regressions/assimp).
// Also refused, as assimp would read them from elsewhere: buffers with a `uri` (another
// file, or a data: URI) and sparse accessors. The precheck (import_prechecks.h) has
// already checked the header and that the chunks tile the file.
#pragma once

#include <string_view>

namespace quadgrasp {

// Throws InputError (malformed) with the first accessor, view or buffer out of bounds.
void check_glb_bounds(std::string_view glb);

}  // namespace quadgrasp
