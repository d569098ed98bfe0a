// Lets one header declare the structs and constants that a GLSL shader and its C++ host both use:
// GLSL sees plain declarations, C++ the same ones inside namespace fxt::shader (XeGTAO's pattern).
#ifndef FXT_SHADERS_COMMON_HOST_SHARED_H
#define FXT_SHADERS_COMMON_HOST_SHARED_H

#ifdef __cplusplus
#include <cstdint>
// GLSL's int and float are 32-bit; a shared struct only means the same thing if C++'s are too.
static_assert(sizeof(int) == 4 && sizeof(float) == 4, "shared shader structs need 32-bit int and float");
#define FXT_SHADER_NAMESPACE_BEGIN namespace fxt::shader {
#define FXT_SHADER_NAMESPACE_END }
#define FXT_SHADER_CONSTANT inline constexpr
#else
#define FXT_SHADER_NAMESPACE_BEGIN
#define FXT_SHADER_NAMESPACE_END
#define FXT_SHADER_CONSTANT const
#endif

#endif  // FXT_SHADERS_COMMON_HOST_SHARED_H
