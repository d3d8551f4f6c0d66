#include "esm/process_main.hpp"

#include <exception>
#include <iostream>
#include <stdexcept>

namespace esm {

int run_main(std::string_view program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::invalid_argument& e) {
    std::cerr << program << ": " << e.what() << "\n(see " << program << " --help)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << program << ": error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace esm
