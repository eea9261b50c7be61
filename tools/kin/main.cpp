#include <iostream>
#include <string>
#include <vector>

#include "tools/kin/kin_cli.hpp"

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  return isc::kin::run(args, std::cin, std::cout, std::cerr);
}
