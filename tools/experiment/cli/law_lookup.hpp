#pragma once
// Laws by the names the flags give; for the setters of --law and --laws, which report what they
// throw as a usage error of that flag.

#include <string_view>
#include <vector>

#include "esm/least_squares_laws.hpp"

namespace esm::cli {

// The law of that name; std::invalid_argument listing the names otherwise.
template <int Dim>
const Law<Dim>& law_named(std::string_view name);

// "a,b,c": those laws, in that order.
std::vector<const Law<6>*> laws_named(std::string_view list);

}  // namespace esm::cli
