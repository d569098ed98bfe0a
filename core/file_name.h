// Names are never paths: a scene's or a setting's name as a file stem that stays inside the
// folder it is written to.
#pragma once

#include <string>
#include <string_view>

namespace fxt {

// Keeps [A-Za-z0-9._-], maps everything else to '_'; never empty, never starts with '.',
// at most 96 characters.
std::string safeFileStem(std::string_view name);

}  // namespace fxt
