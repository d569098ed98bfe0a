// The magnitudes a scene may hold, and the checks that hold every loader to them. Geometry
// reaches Embree as float32 (positions, instance transforms, ray origins), so every number from
// a file is range-checked where it is read (the message names the file, field and value) and
// the composed world-space result is checked once more over the whole shutter, so that nested
// nodes whose fields each pass cannot add up to something float32 cannot trace.
// The limits and their reasons are listed in docs/scene-format.md ("Limits").
#pragma once

#include <string>

#include "core/math.h"
#include "scenes/scene.h"

namespace fxt::limits {

// |world coordinate| of any vertex and of the camera at any time the shutter is open. float32
// spacing is 1 m at 1e7: beyond it a meter-sized object is not even representable.
inline constexpr double kMaxWorldCoordinate = 1e7;
// |object-space coordinate| of a mesh vertex, and |translation| of a glTF node (in its parent's
// units, which a scale may shrink). Far below float32's 3.4e38 so that Embree's bounds
// arithmetic cannot overflow.
inline constexpr double kMaxObjectCoordinate = 1e12;
// |s| of each scale component a file gives (manifest transform or key, glTF node or key).
inline constexpr double kMinScale = 1e-6;
inline constexpr double kMaxScale = 1e6;
// Per-axis scale of a composed world transform (the diagonal of its QR factor, what Embree's
// quaternion decomposition receives): nested scales may multiply, but not to a singular or
// overflowing transform.
inline constexpr double kMinWorldScale = 1e-9;
inline constexpr double kMaxWorldScale = 1e9;
// |linear velocity| component, m/frame: within one exposure (at most 1 frame) a point moves at
// most this far, which keeps it inside kMaxWorldCoordinate's order.
inline constexpr double kMaxSpeed = 1e7;
// |angular velocity| component and |Euler angle|, degrees (per frame for velocities): 2,778
// turns; Embree's 129 time steps cannot follow more than 64 turns per exposure anyway.
inline constexpr double kMaxDegrees = 1e6;
// Frame times (keyframe t, the shutter center) and glTF animation seconds.
inline constexpr double kMaxFrameTime = 1e6;
inline constexpr double kMaxSeconds = 1e9;
// Linear radiance of the background, and the lighting's ambient and strength: finite in
// float32 however they combine (color * (ambient + strength) <= 2e6).
inline constexpr double kMaxRadiance = 1e6;
// Camera near plane: the G-buffer projects points behind the camera at 1e-3 * near, so a
// smaller near could push velocities past float32.
inline constexpr double kMinNear = 1e-6;
// Camera far plane (depth-format emulation only; rays are unbounded).
inline constexpr double kMaxFar = 1e9;

// Scene and object names are display names (tables, logs, EXR headers), never paths: any
// printable text up to this many bytes; control characters (NUL, newline, escape) are refused.
inline constexpr std::size_t kMaxNameBytes = 256;

// Per-field checks; `where` names the file and field ("a.scene.json: objects[2].transform.scale").
void checkName(const std::string& name, const std::string& where);
void checkScale(const dvec3& s, const std::string& where);
void checkTranslation(const dvec3& t, double bound, const std::string& where);
void checkVelocity(const dvec3& v, const std::string& where);
void checkDegrees(const dvec3& deg, const std::string& where);
void checkQuaternion(const dquat& q, const std::string& where);  // finite, non-zero, |q_i| <= 1e6
void checkRadiance(const dvec3& c, const std::string& where);    // finite, in [0, kMaxRadiance]

// The composed result over the shutter, for every instance and the camera: finite world
// transforms whose per-axis scales lie in [kMinWorldScale, kMaxWorldScale], and every mesh's
// world bounding box and the camera inside |x| <= kMaxWorldCoordinate, at the shutter's ends,
// its center, 16 intervals between them and every key time inside it; the background and the
// lighting. (Object-space vertices are held to kMaxObjectCoordinate by validateMesh.) `where`
// is the scene file, for messages.
void checkSceneMagnitudes(const Scene& scene, const std::string& where);

}  // namespace fxt::limits
