// Options handed through to a library by its own names (Ipopt's, say),
// checked against that library's registry when the solver is built.
#pragma once

#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace hst {

using PassThroughValue = std::variant<int, double, std::string>;
using PassThroughOptions = std::vector<std::pair<std::string, PassThroughValue>>;

}  // namespace hst
