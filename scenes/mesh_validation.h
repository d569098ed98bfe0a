// Checks every loader applies to a mesh before it reaches the ray tracer: finite positions,
// indices in range, and a policy for zero-area triangles. Errors name where the mesh came from.
#pragma once

#include <cstddef>
#include <string>

#include "scenes/scene.h"

namespace fxt {

enum class DegenerateTriangles {
  Error,  // the default: a zero-area triangle is reported as bad input
  Drop,   // remove them, with a warning that counts them
};

// `where` is the context for messages, e.g. "Suzanne.gltf: mesh 'Suzanne' primitive 0".
// Throws fxt::Error on NaN/Inf positions, out-of-range indices, mismatched uv count, an empty
// mesh, or (policy Error) a zero-area triangle. Returns how many triangles were dropped.
std::size_t validateMesh(Mesh& mesh, const std::string& where, DegenerateTriangles policy);

}  // namespace fxt
