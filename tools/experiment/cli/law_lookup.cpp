#include "law_lookup.hpp"

#include <sstream>
#include <stdexcept>
#include <string>

namespace esm::cli {

template <int Dim>
const Law<Dim>& law_named(std::string_view name) {
  if (const Law<Dim>* law = find_law<Dim>(name)) return *law;
  // Appended piece by piece: GCC 12 warns wrongly (-Wrestrict) about "literal" + std::string chains.
  std::string names;
  for (const Law<Dim>& law : laws<Dim>()) names.append(names.empty() ? "" : ", ").append(law.info.name);
  throw std::invalid_argument(std::string("unknown law '").append(name).append("'; the laws are ").append(names));
}

template const Law<2>& law_named<2>(std::string_view name);
template const Law<6>& law_named<6>(std::string_view name);

std::vector<const Law<6>*> laws_named(std::string_view list) {
  std::vector<const Law<6>*> chosen;
  std::istringstream in{std::string(list)};
  for (std::string name; std::getline(in, name, ',');) chosen.push_back(&law_named<6>(name));
  return chosen;
}

}  // namespace esm::cli
