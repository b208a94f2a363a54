#pragma once
// Private helpers shared by the library reader and writer (nlohmann_json).
#include <nlohmann/json.hpp>

namespace polydem::detail {
using ojson = nlohmann::ordered_json;
}  // namespace polydem::detail
