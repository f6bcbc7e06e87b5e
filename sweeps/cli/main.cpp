#include <iostream>

#include "sweeps/cli/exit_codes.hpp"

int main(int argc, char** argv) {
  return ctrlsweep::cli::run_cli(argc, argv, std::cout, std::cerr);
}
