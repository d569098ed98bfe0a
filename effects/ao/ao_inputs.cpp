#include "effects/ao/ao_inputs.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <vector>

#include "core/error.h"
#include "effects/ao/production_formats.h"
#include "shaders/ao/ao_shared.h"

namespace fxt {

namespace {

// The shaders' test (safeNormalize), in double: a normal they will replace.
bool usableNormal(const glm::vec3& n) {
  const double n2 = double(n.x) * n.x + double(n.y) * n.y + double(n.z) * n.z;
  return n2 > shader::kAoMinNormal2 && n2 < shader::kAoMaxNormal2;
}

bool isSurface(float z) { return !std::isnan(z) && z < std::numeric_limits<float>::infinity(); }

}  // namespace

AoEffectInputs aoEffectInputs(const Image& g, const AoCamera& camera) {
  // channel() throws naming the missing channel and the ones the image has.
  const auto z = g.channel(aochannels::kDepth);
  const auto nx = g.channel(aochannels::kNormal[0]);
  const auto ny = g.channel(aochannels::kNormal[1]);
  const auto nz = g.channel(aochannels::kNormal[2]);
  AoEffectInputs in{TexelGrid<float>(g.width(), g.height()),
                    TexelGrid<glm::vec3>(g.width(), g.height()), camera};
  for (std::size_t i = 0; i < g.pixelCount(); ++i) {
    in.depth.texels[i] = z[i];
    in.normals.texels[i] = glm::vec3(camera.worldToCamera * glm::dvec3(nx[i], ny[i], nz[i]));
  }
  return in;
}

std::string AoInputHealth::describe() const {
  std::vector<std::string> parts;
  if (badDepth) parts.push_back(fmt::format("{} NaN or negative depths (NaN read as sky, negative as 0)", badDepth));
  if (badNormals) parts.push_back(fmt::format("{} zero or non-finite normals (read as facing the camera)", badNormals));
  if (nearClipped) parts.push_back(fmt::format("{} surfaces nearer than the near plane (stored at it)", nearClipped));
  if (farClipped) parts.push_back(fmt::format("{} surfaces at or past the far plane (read as sky)", farClipped));
  return fmt::format("{}", fmt::join(parts, ", "));
}

AoStoredInputs storeAoInputs(const AoEffectInputs& in, const AoEffectSettings& s) {
  AoStoredInputs out;
  out.depth = TexelGrid<float>(in.width(), in.height());
  const bool emulated = s.depthFormat != DepthFormat::Linear;
  const double nearPlane = in.camera.nearPlane;
  const double farPlane = in.camera.farPlane;
  const float clear = depthClearValue(s.reversedZ);
  for (std::size_t i = 0; i < in.depth.texels.size(); ++i) {
    const float z = in.depth.texels[i];
    out.health.badDepth += std::isnan(z) || z < 0.0f;
    if (!emulated) {
      out.depth.texels[i] = z;
      continue;
    }
    if (!isSurface(z)) {
      out.depth.texels[i] = clear;  // sky and NaN: the buffer's clear value
      continue;
    }
    out.health.nearClipped += z < nearPlane;
    const float stored = storedDepth(deviceDepth(z, nearPlane, farPlane, s.reversedZ), s.depthFormat);
    out.health.farClipped += stored == clear;
    out.depth.texels[i] = stored;
  }
  if (s.normalSource == NormalSource::Depth) return out;

  FXT_CHECK_MSG(in.normals.width == in.width() && in.normals.height == in.height(),
                "normals {}x{} for depth {}x{}", in.normals.width, in.normals.height, in.width(),
                in.height());
  out.normals = TexelGrid<glm::vec4>(in.width(), in.height());
  for (std::size_t i = 0; i < in.normals.texels.size(); ++i) {
    const glm::vec3 n = in.normals.texels[i];
    if (isSurface(in.depth.texels[i]) && !usableNormal(n)) ++out.health.badNormals;
    out.normals.texels[i] = s.normalEncoding == NormalEncoding::Oct8
                                ? glm::vec4(octahedralEncode8(glm::dvec3(n)), 0.0f, 0.0f)
                                : glm::vec4(n, 0.0f);
  }
  return out;
}

}  // namespace fxt
