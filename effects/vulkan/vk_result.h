// Every VkResult is checked, and a failure is reported by the call and the result's name:
// "vkCreateDevice failed: VK_ERROR_FEATURE_NOT_PRESENT".
#pragma once

#include <vulkan/vulkan.h>

#include <string_view>

namespace fxt::vk {

// "VK_ERROR_DEVICE_LOST"; "VkResult(-12345)" for a code this build does not know.
[[nodiscard]] const char* resultName(VkResult result);

// Throws fxt::Error naming the function called in `call` and the result, unless VK_SUCCESS.
void check(VkResult result, std::string_view call);

}  // namespace fxt::vk

#define FXT_VK_CHECK(call) ::fxt::vk::check((call), #call)
