// SPDX-License-Identifier: BSD-3-Clause
#include "commands.hpp"

#include <exception>
#include <iostream>

namespace octoray::cli {

int run_command(const std::function<int()>& body) {
  try {
    return body();
  } catch (const std::exception& error) {
    // IoError and the library's other errors already name the file and the place.
    std::cout.flush();
    std::cerr << "octoray: " << error.what() << std::endl;
    return kExitBadInput;
  }
}

}  // namespace octoray::cli
